#include "reports/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <utility>

#include "analysis/discussion/cosine_similarity.h"
#include "analysis/discussion/tsne.h"
#include "analysis/metrics/evaluation.h"
#include "analysis/model/feasibility_model.h"
#include "analysis/metrics/roc.h"
#include "common/atomic_file.h"
#include "common/output_schema.h"
#include "common/readable_number.h"
#include "common/staged_folder.h"
#include "geometry/assembly_geometry.h"
#include "graph/grace_features.h"
#include "reports/colours.h"
#include "reports/plots.h"
#include "reports/render.h"

namespace feasiflow::reports {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string img(const std::string& file, const std::string& alt) {
  return fmt::format("<img src=\"{}\" alt=\"{}\">", escape(file), escape(alt));
}

// Table 1 as HTML from the evaluation metrics.
std::string table_html(const nlohmann::json& metrics) {
  if (metrics.empty()) return "";
  std::vector<std::string> keys;
  for (auto it = metrics[0]["by_part_count"].begin(); it != metrics[0]["by_part_count"].end(); ++it) {
    if (it.key() != "all") keys.push_back(it.key());
  }
  keys.push_back("all");
  std::string out = "<table><tr><th>classifier</th>";
  for (const auto& k : keys) out += k == "all" ? "<th>all</th>" : fmt::format("<th>{} parts</th>", k);
  out += "</tr>";
  for (const auto& m : metrics) {
    out += "<tr><td>" + escape(m["name"].get<std::string>()) + "</td>";
    for (const auto& k : keys) {
      const auto& a = m["by_part_count"][k]["auroc"];
      out += a.is_null() ? "<td>–</td>" : fmt::format("<td>{:.3f}</td>", a.get<double>());
    }
    out += "</tr>";
  }
  return out + "</table>";
}

constexpr const char* kStyle = R"(body{font-family:"DejaVu Sans",sans-serif;margin:24px;color:#222;max-width:1400px}
h1{font-size:24px}h2{font-size:20px;border-bottom:1px solid #ccc;padding-bottom:4px;margin-top:32px}
table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #bbb;padding:4px 10px;text-align:left}
img{max-width:100%;margin:4px;border:1px solid #eee}.feasible{color:#0072b2;font-weight:bold}
.infeasible{color:#d55e00;font-weight:bold}.out_of_domain{color:#777;font-weight:bold}.grid{display:flex;flex-wrap:wrap;align-items:flex-start}.grid img{max-width:620px}
code{background:#f4f4f4;padding:1px 4px})";

// Marks the page once every image has loaded (or failed): the browser test reads it.
constexpr const char* kImageCheck = R"(<script>
window.addEventListener('load', function () {
  var images = document.images, broken = 0;
  for (var i = 0; i < images.length; ++i) if (!images[i].complete || images[i].naturalWidth === 0) ++broken;
  var s = document.getElementById('image-status');
  s.setAttribute('data-images', images.length);
  s.setAttribute('data-broken', broken);
  s.textContent = images.length + ' images, ' + broken + ' broken';
});
</script>)";


// Labels without a data set to fit baselines on: the model's own row of the table and its ROC.
analysis::Evaluation own_evaluation(const analysis::FeasibilityScorer& model, const std::vector<ReportDesign>& designs, const ScoredDesigns& s) {
  analysis::Evaluation own;
  analysis::ClassifierScores nf{model.classifier_name(), model.classifier_column(), {}, model.threshold(), {}, {}};
  for (std::size_t i = 0; i < designs.size(); ++i) {
    if (!s.labelled[i]) continue;
    own.rows.push_back({designs[i].id, static_cast<int>(designs[i].assembly.parts.size()), s.feasible[i]});
    nf.scores.push_back(s.scores[i].score);
  }
  own.classifiers.push_back(nf);
  return own;
}

// The file name stem of each design's images under designs/: its id with every character but
// letters, digits, '-', '_' and inner '.' replaced by '_' (a design named "../.." or "a/b" writes
// nowhere but designs/), made unique with "-2", "-3"… (two designs of one name keep their own images).
std::vector<std::string> image_stems(const std::vector<ReportDesign>& designs) {
  std::vector<std::string> stems;
  std::set<std::string> taken;
  for (const ReportDesign& d : designs) {
    std::string name = d.id.empty() ? "design" : d.id;
    for (std::size_t c = 0; c < name.size(); ++c) {
      const unsigned char ch = static_cast<unsigned char>(name[c]);
      if (!(std::isalnum(ch) || ch == '-' || ch == '_' || (ch == '.' && c > 0))) name[c] = '_';
    }
    std::string stem = name;
    for (int k = 2; !taken.insert(stem).second; ++k) stem = name + "-" + std::to_string(k);
    stems.push_back("designs/" + stem);
  }
  return stems;
}

// A design's section of the page and its summary.json entry; writes its PNGs (folder/stem*.png).
std::pair<std::string, nlohmann::json> design_section(const analysis::FeasibilityScorer& model, const ReportDesign& d, const ScoredDesigns& scored,
                                                      std::size_t i, const std::string& stem, geometry::SegmentedMeshCache& cache,
                                                      const std::filesystem::path& folder) {
  const analysis::FeasibilityScore& s = scored.scores[i];
  const analysis::DesignExplanation& e = d.explanation;
  const geometry::AssemblyGeometry& geometry = scored.geometries[i];
  RenderOptions view;
  view.catalog = model.part_catalog();
  const Image three_quarter = render_assembly(geometry, view);
  view.view = RenderOptions::View::top;
  const Image top = render_assembly(geometry, view);
  write_png(side_by_side({three_quarter, top}), folder / (stem + ".png"));

  std::vector<double> sensitivity;
  for (const auto& p : e.map.parts) sensitivity.push_back(p.sensitivity);
  RenderOptions gradient_view;
  gradient_view.catalog = model.part_catalog();
  gradient_view.part_colours = colours_for_values(sensitivity);
  gradient_view.highlight_contacts = false;
  for (const auto& p : e.map.parts) {
    // The move that raises the score most by 20 mm, drawn where it is worth at least 0.05 nats.
    const Eigen::Vector2d g = p.score_per_mm;
    if (g.norm() * 20.0 >= 0.05) gradient_view.arrows.push_back({p.part, g.normalized() * 40.0});
  }
  write_png(side_by_side({render_assembly(geometry, gradient_view), colour_bar(sensitivity, "sensitivity", gradient_view.height)}),
            folder / (stem + "-gradient.png"));

  // The keys of score --json for the same things (docs/formats.md): no verdict outside the domain.
  nlohmann::json entry = {{"design", d.id}, {"path", d.path}, {"n_parts", d.assembly.parts.size()}, {"score", s.score},
                          {"score_name", model.score_name()}, {"log_q", s.log_q}, {"base", s.base}, {"log_det", s.log_det}, {"delta", model.threshold()},
                          {"feasible", s.out_of_domain.empty() ? nlohmann::json(s.feasible) : nlohmann::json()},
                          {"status", analysis::status(s)}, {"out_of_domain", s.out_of_domain},
                          {"explanation", analysis::to_json(e)}, {"images", {stem + ".png", stem + "-gradient.png"}}};
  if (scored.labelled[i]) entry["label_feasible"] = scored.feasible[i];
  std::string reasons_html;
  if (e.diagnosis) {
    reasons_html = "<p>Planner's reasons (deepest partial sequence):</p><ul>";
    for (const auto& r : e.reasons) {
      reasons_html += fmt::format("<li><code>{}</code>: {}{}</li>", escape(r.part), escape(graph::to_string(r.constraint)),
                                  r.parts.empty() ? "" : " (" + escape(fmt::format("{}", fmt::join(r.parts, ", "))) + ")");
    }
    reasons_html += fmt::format("</ul><p>Most blamed by the gradient map: <code>{}</code> ({}).</p>", escape(e.diagnosis->most_blamed),
                                e.diagnosis->agree ? "named by the planner" : "not named by the planner");
  }
  std::string counterfactual_html;
  if (e.counterfactual) {
    const analysis::Counterfactual& c = *e.counterfactual;
    if (!c.moves.empty()) {
      const geometry::AssemblyGeometry after = geometry::derive_assembly_geometry(c.design, cache);
      RenderOptions before_view;
      before_view.catalog = model.part_catalog();
      before_view.view = RenderOptions::View::top;
      std::map<std::string, Eigen::Vector2d> total;
      for (const auto& m : c.moves) total[m.part] += m.translation_mm;
      for (const auto& [part, t] : total) {
        for (std::size_t p = 0; p < d.assembly.parts.size(); ++p) {
          if (d.assembly.parts[p].id == part) before_view.arrows.push_back({static_cast<int>(p), t});
        }
      }
      RenderOptions after_view;
      after_view.catalog = model.part_catalog();
      after_view.view = RenderOptions::View::top;
      write_png(side_by_side({render_assembly(geometry, before_view), render_assembly(after, after_view)}),
                folder / (stem + "-counterfactual.png"));
      entry["images"].push_back(stem + "-counterfactual.png");
    }
    std::string moves;
    for (const auto& m : c.moves) moves += fmt::format("<code>{}</code> by ({:+.0f}, {:+.0f}) mm; ", escape(m.part), m.translation_mm.x(), m.translation_mm.y());
    if (c.verified && c.moves.empty()) {
      counterfactual_html = "<p>Counterfactual: none needed — the planner can assemble the design as it is (the model's verdict is a false alarm).</p>";
    } else {
      counterfactual_html = fmt::format(
          "<p>Counterfactual: {} move(s), {:.0f} mm in all: {} {} {} → {}; planner: <b>{}</b>{}.</p>{}", c.moves.size(), c.total_mm, moves,
          escape(model.score_name()), common::readable_number(c.score_before), common::readable_number(c.score_after),
          escape(analysis::planner_status_name(c)), c.verified ? " (verified)" : "",
          c.moves.empty() ? "" : img(stem + "-counterfactual.png", d.id + " before and after (top view)"));
    }
  }
  const std::string html = fmt::format(
      "<h2 id=\"{0}\">{0}</h2><p>{1}: <span class=\"{2}\">{3}</span>{4}</p>"
      "<div class=\"grid\">{5}{6}</div>{7}{8}",
      escape(d.id), escape(analysis::score_text(s, model.score_kind(), model.score_name(), model.threshold())), analysis::status(s),
      !s.out_of_domain.empty() ? escape("outside the model's domain: " + fmt::format("{}", fmt::join(s.out_of_domain, "; ")))
      : s.feasible            ? "predicted feasible"
                              : "predicted infeasible",
      scored.labelled[i] ? fmt::format(" — planner label: {}", scored.feasible[i] ? "feasible" : "infeasible") : "",
      img(stem + ".png", d.id + " three-quarter and top view"), img(stem + "-gradient.png", d.id + " gradient map"), reasons_html,
      counterfactual_html);
  return {html, entry};
}

// The summary figures (histograms of the score, log q and its terms, ROC, t-SNE and similarity maps of input
// and latent space) as PNGs, and their <img> tags.
std::string summary_figures(const analysis::FeasibilityScorer& model, const ScoredDesigns& s, const std::optional<analysis::Evaluation>& evaluation,
                            const ReportOptions& options, const std::filesystem::path& folder) {
  const std::size_t n = s.scores.size();
  std::string figures;
  // The histograms show the designs inside the model's domain only: one outside has a score that
  // says nothing (log q of −10¹⁰ beside the others' hundreds), and would squash them into one bar.
  std::size_t outside = 0;
  for (const auto& score : s.scores) outside += score.out_of_domain.empty() ? 0 : 1;
  // Labelled designs split by class, or all designs as one group.
  auto by_class = [&](const std::function<void(Series&, std::size_t)>& add) {
    if (!s.both_classes) {
      Series all{"designs", {}, {}, kFeasibleColour};
      for (std::size_t i = 0; i < n; ++i) {
        if (s.scores[i].out_of_domain.empty()) add(all, i);
      }
      return std::vector<Series>{all};
    }
    Series f{"feasible", {}, {}, kFeasibleColour}, inf{"infeasible", {}, {}, kInfeasibleColour};
    for (std::size_t i = 0; i < n; ++i) {
      if (s.labelled[i] && s.scores[i].out_of_domain.empty()) add(s.feasible[i] ? f : inf, i);
    }
    return std::vector<Series>{f, inf};
  };
  if (outside > 0) {
    figures += fmt::format("<p class=\"note\">{} of {} designs lie outside the model's domain: the histograms leave them out.</p>", outside, n);
  }
  auto terms = [&](const Eigen::VectorXd& v, const std::string& name, const std::string& file, std::optional<double> marker) {
    if (outside == n) return;  // nothing inside the domain to show
    const auto series = by_class([&](Series& g, std::size_t i) { g.values.push_back(v(static_cast<Eigen::Index>(i))); });
    const std::string title = (s.both_classes ? name + " by class" : name) + (outside > 0 ? fmt::format(" ({} outside the domain left out)", outside) : "");
    write_png(histogram_plot(series, {title, name, "density"}, 30, marker, marker ? "δ" : ""), folder / file);
    figures += img(file, name + " histogram");
  };
  const bool log_q_is_score = model.score_kind() == analysis::ScoreKind::log_q;
  if (!log_q_is_score) {
    Eigen::VectorXd score(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) score(static_cast<Eigen::Index>(i)) = s.scores[i].score;
    terms(score, model.score_name(), "score.png", model.threshold());
  }
  // A flow's views (log q, its terms, the latent space) are of one model: an ensemble's first member's.
  const std::string of_flow = model.models().size() > 1 ? " (first member)" : "";
  terms(s.flow_scores.log_q, "log q" + of_flow, "log_q.png", log_q_is_score ? std::optional<double>(model.threshold()) : std::nullopt);
  terms(s.flow_scores.base, "base term log p(z)" + of_flow, "base.png", std::nullopt);
  terms(s.flow_scores.log_det, "log-det term" + of_flow, "log_det.png", std::nullopt);

  if (evaluation) {
    std::vector<bool> positive;
    for (const auto& r : evaluation->rows) positive.push_back(r.feasible);
    std::vector<Series> curves, precision_recall;
    int colour = 0;
    for (const auto& classifier : evaluation->classifiers) {
      Series c{fmt::format("{} ({:.3f})", classifier.column, analysis::auroc(classifier.scores, positive)), {}, {}, colour};
      for (const auto& p : analysis::roc_curve(classifier.scores, positive)) c.x.push_back(p.false_positive_rate), c.values.push_back(p.true_positive_rate);
      curves.push_back(c);
      Series pr{fmt::format("{} ({:.3f})", classifier.column, analysis::average_precision(classifier.scores, positive)), {}, {}, colour++};
      for (const auto& p : analysis::precision_recall_curve(classifier.scores, positive)) pr.x.push_back(p.recall), pr.values.push_back(p.precision);
      precision_recall.push_back(pr);
    }
    write_png(roc_plot(curves, {"ROC (legend: AUROC)", "false positive rate", "true positive rate"}), folder / "roc.png");
    figures += img("roc.png", "ROC curves");
    const double feasible_share = static_cast<double>(std::count(positive.begin(), positive.end(), true)) / static_cast<double>(positive.size());
    write_png(precision_recall_plot(precision_recall, {"precision–recall, feasible = positive (legend: average precision)", "recall", "precision"},
                                    feasible_share),
              folder / "precision_recall.png");
    figures += img("precision_recall.png", "precision-recall curves");
  }
  if (n >= 8) {
    analysis::TsneOptions t;
    t.iterations = options.tsne_iterations;
    for (const auto& [space, x] : {std::pair<std::string, const Eigen::MatrixXd*>{"input", &s.embeddings}, {"latent", &s.flow_scores.latent}}) {
      const Eigen::MatrixXd map2d = analysis::tsne(*x, t);
      const auto groups = by_class([&](Series& g, std::size_t i) {
        g.x.push_back(map2d(static_cast<Eigen::Index>(i), 0));
        g.values.push_back(map2d(static_cast<Eigen::Index>(i), 1));
      });
      write_png(scatter_plot(groups, {"t-SNE of the " + space + " space" + of_flow, "t-SNE 1", "t-SNE 2"}), folder / ("tsne_" + space + ".png"));
      figures += img("tsne_" + space + ".png", "t-SNE " + space);
      const analysis::SimilarityMatrix sim = analysis::cosine_similarity(*x, s.feasible);
      write_png(heatmap_plot(sim.matrix, {fmt::format("cosine similarity, {} space{} (feasible first)", space, of_flow), "samples", "cosine similarity"}, -1.0, 1.0,
                             s.both_classes ? std::optional<int>(static_cast<int>(sim.n_feasible)) : std::nullopt),
                folder / ("similarity_" + space + ".png"));
      figures += img("similarity_" + space + ".png", "similarity " + space);
    }
  }
  return figures;
}

}  // namespace

std::filesystem::path check_report_folder(const std::filesystem::path& out) {
  return common::checked_folder_target(out, "summary.json", "--out", "feasiflow report");
}

ScoredDesigns score_designs(const analysis::FeasibilityScorer& model, const std::vector<ReportDesign>& designs, const ReportOptions& options) {
  geometry::SegmentedMeshCache cache(options.geometry);
  ScoredDesigns s;
  std::vector<graph::GraceGraph> graphs;
  std::vector<std::string> ids;
  for (const auto& d : designs) {
    s.geometries.push_back(geometry::derive_assembly_geometry(d.assembly, cache));
    graphs.push_back(graph::make_grace_graph(graph::build_assembly_graph(s.geometries.back())));
    ids.push_back(d.id);
  }
  s.scores = model.score(graphs, ids);
  const analysis::FeasibilityModel& first = *model.models().front();
  s.embeddings = first.embed(graphs);
  s.flow_scores = first.flow.score(s.embeddings);
  bool seen[2] = {false, false};
  for (const auto& d : designs) {
    s.labelled.push_back(d.assembly.label.has_value());
    s.feasible.push_back(d.assembly.label && d.assembly.label->feasible);
    if (s.labelled.back()) seen[s.feasible.back() ? 1 : 0] = true;
  }
  s.both_classes = seen[0] && seen[1];
  return s;
}

std::string write_report_sections(const analysis::FeasibilityScorer& model, const std::vector<ReportDesign>& designs, const ScoredDesigns& scored,
                                  const ReportOptions& options, const std::filesystem::path& folder, std::size_t begin, std::size_t end,
                                  const std::function<void()>& progress) {
  if (begin > end || end > designs.size() || scored.scores.size() != designs.size()) throw std::invalid_argument("report: sections out of range");
  for (std::size_t i = begin; i < end; ++i) {
    const ReportDesign& d = designs[i];
    if (d.explanation.design != d.assembly.name || d.explanation.map.parts.size() != d.assembly.parts.size()) {
      throw std::invalid_argument("report: the explanation of " + d.id + " is not of its design");
    }
  }
  // Every block's writer may make designs/ at once: an error is only an error if it is not there.
  std::error_code ec;
  std::filesystem::create_directories(folder / "designs", ec);
  if (!std::filesystem::is_directory(folder / "designs")) throw std::filesystem::filesystem_error("cannot make the folder", folder / "designs", ec);
  geometry::SegmentedMeshCache cache(options.geometry);
  const std::vector<std::string> stems = image_stems(designs);
  nlohmann::json sections = nlohmann::json::array();
  for (std::size_t i = begin; i < end; ++i) {
    auto [html, entry] = design_section(model, designs[i], scored, i, stems[i], cache, folder);
    sections.push_back({{"html", std::move(html)}, {"entry", std::move(entry)}});
    if (progress) progress();
  }
  return sections.dump();
}

ReportSummary finish_report(const analysis::FeasibilityScorer& model, const std::vector<ReportDesign>& designs, const ScoredDesigns& scored,
                            std::optional<analysis::Evaluation> evaluation, const ReportOptions& options, const std::filesystem::path& folder,
                            const std::vector<std::string>& sections) {
  if (designs.empty()) throw std::invalid_argument("report: no designs");
  std::string html_sections;
  nlohmann::json summary_designs = nlohmann::json::array();
  for (const std::string& block : sections) {
    for (auto& section : nlohmann::json::parse(block)) {
      html_sections += section.at("html").get<std::string>();
      summary_designs.push_back(std::move(section.at("entry")));
    }
  }
  if (summary_designs.size() != designs.size()) throw std::invalid_argument("report: the sections do not cover the designs");
  ReportSummary summary;
  summary.designs = designs.size();
  for (const analysis::FeasibilityScore& s : scored.scores) {
    (!s.out_of_domain.empty() ? summary.outside_domain : s.feasible ? summary.predicted_feasible : summary.predicted_infeasible)++;
  }
  if (!evaluation && scored.both_classes) evaluation = own_evaluation(model, designs, scored);
  const std::string figures = summary_figures(model, scored, evaluation, options, folder);
  const std::string table = evaluation ? table_html(analysis::evaluation_metrics(*evaluation)) : "";
  const std::string html = fmt::format(
      "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>feasiflow report</title><style>{}</style></head><body>"
      "<h1>feasiflow feasibility report</h1><p>{} designs: {} predicted feasible, {} predicted infeasible, {} outside the model's domain "
      "(δ = {} on {}).</p>"
      "<p id=\"image-status\">images not checked</p>{}<div class=\"grid\">{}</div>{}{}</body></html>\n",
      kStyle, designs.size(), summary.predicted_feasible, summary.predicted_infeasible, summary.outside_domain,
      common::readable_number(model.threshold()), escape(model.score_name()), table, figures,
      html_sections, kImageCheck);
  common::write_file_atomically(folder / "index.html", html);
  common::write_file_atomically(folder / "summary.json",
                                common::with_schema("report_summary", {{"designs", summary_designs}, {"score", analysis::to_string(model.score_kind())},
                                               {"delta", model.threshold()},
                                               {"predicted_feasible", summary.predicted_feasible},
                                               {"predicted_infeasible", summary.predicted_infeasible},
                                               {"outside_domain", summary.outside_domain},
                                               {"evaluation", evaluation ? analysis::evaluation_metrics(*evaluation) : nlohmann::json()}})
                                    .dump(2) + "\n");
  return summary;
}

}  // namespace feasiflow::reports
