#include "reports/report.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <map>

#include "analysis/discussion/cosine_similarity.h"
#include "analysis/discussion/tsne.h"
#include "analysis/experiment/table1_experiment.h"
#include "analysis/explanations/counterfactual.h"
#include "analysis/explanations/diagnosis.h"
#include "analysis/explanations/gradient_map.h"
#include "analysis/metrics/roc.h"
#include "common/atomic_file.h"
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
.infeasible{color:#d55e00;font-weight:bold}.grid{display:flex;flex-wrap:wrap;align-items:flex-start}.grid img{max-width:620px}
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

}  // namespace

ReportSummary write_report(const analysis::FeasibilityModel& model, const std::vector<ReportDesign>& designs,
                           std::optional<analysis::Evaluation> evaluation, const ReportOptions& options,
                           const std::filesystem::path& folder, const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (designs.empty()) throw std::invalid_argument("report: no designs");
  std::filesystem::create_directories(folder / "designs");
  geometry::SegmentedMeshCache cache;

  // Scores, embeddings and latents of all designs at once.
  std::vector<geometry::AssemblyGeometry> geometries;
  std::vector<graph::GraceGraph> graphs;
  std::vector<std::string> ids;
  for (const auto& d : designs) {
    geometries.push_back(geometry::derive_assembly_geometry(d.assembly, {}, &cache));
    graphs.push_back(graph::make_grace_graph(graph::build_assembly_graph(geometries.back())));
    ids.push_back(d.id);
  }
  const Eigen::MatrixXd embeddings = model.embed(graphs);
  const flow::FlowScores flow_scores = model.flow.score(embeddings);
  const std::vector<analysis::FeasibilityScore> scores = model.verdicts(flow_scores, ids);
  std::vector<bool> labelled(designs.size()), feasible(designs.size());
  bool both_classes[2] = {false, false};
  for (std::size_t i = 0; i < designs.size(); ++i) {
    labelled[i] = designs[i].assembly.label.has_value();
    feasible[i] = labelled[i] && designs[i].assembly.label->feasible;
    if (labelled[i]) both_classes[feasible[i] ? 1 : 0] = true;
  }
  const bool classes = both_classes[0] && both_classes[1];
  if (!evaluation && classes) {
    // Labels without a data set to fit baselines on: the flow's own row of the table and its ROC.
    analysis::Evaluation own;
    analysis::ClassifierScores nf{analysis::classifier_name(model), analysis::classifier_column(model), {}, model.delta, {}};
    for (std::size_t i = 0; i < designs.size(); ++i) {
      if (!labelled[i]) continue;
      own.rows.push_back({designs[i].id, static_cast<int>(designs[i].assembly.parts.size()), feasible[i]});
      nf.scores.push_back(scores[i].log_q);
    }
    own.classifiers.push_back(nf);
    evaluation = own;
  }

  nlohmann::json summary_designs = nlohmann::json::array();
  std::string sections;
  ReportSummary summary;
  summary.designs = designs.size();
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const ReportDesign& d = designs[i];
    const analysis::FeasibilityScore& s = scores[i];
    (s.feasible ? summary.predicted_feasible : summary.predicted_infeasible)++;
    const std::string stem = "designs/" + d.id;
    const geometry::AssemblyGeometry& geometry = geometries[i];
    RenderOptions view;
    const Image three_quarter = render_assembly(geometry, view);
    view.view = RenderOptions::View::top;
    const Image top = render_assembly(geometry, view);
    write_png(side_by_side({three_quarter, top}), folder / (stem + ".png"));

    const analysis::GradientMap map = analysis::gradient_map(model, d.assembly, cache);
    std::vector<double> sensitivity;
    for (const auto& p : map.parts) sensitivity.push_back(p.sensitivity);
    RenderOptions gradient_view;
    gradient_view.part_colours = colours_for_values(sensitivity);
    gradient_view.highlight_contacts = false;
    for (const auto& p : map.parts) {
      // The move that raises log q most by 20 mm, drawn where it is worth at least 0.05 nats.
      const Eigen::Vector2d g = p.log_q_per_mm;
      if (g.norm() * 20.0 >= 0.05) gradient_view.arrows.push_back({p.part, g.normalized() * 40.0});
    }
    write_png(side_by_side({render_assembly(geometry, gradient_view), colour_bar(sensitivity, "sensitivity", gradient_view.height)}),
              folder / (stem + "-gradient.png"));

    nlohmann::json entry = {{"id", d.id}, {"n_parts", d.assembly.parts.size()}, {"log_q", s.log_q}, {"base", s.base},
                            {"log_det", s.log_det}, {"delta", model.delta}, {"predicted_feasible", s.feasible},
                            {"gradient_map", analysis::to_json(map)}, {"images", {stem + ".png", stem + "-gradient.png"}}};
    if (labelled[i]) entry["label_feasible"] = feasible[i];
    const auto reasons = labelled[i] ? analysis::blocking_reasons(d.assembly.label->reasons) : std::vector<analysis::BlockingReason>{};
    std::string reasons_html;
    if (!reasons.empty()) {
      const analysis::Diagnosis diagnosis = analysis::diagnose(map, reasons);
      entry["diagnosis"] = {{"most_blamed", diagnosis.most_blamed}, {"agree", diagnosis.agree}};
      reasons_html = "<p>Planner's reasons (deepest partial sequence):</p><ul>";
      for (const auto& r : reasons) {
        reasons_html += fmt::format("<li><code>{}</code>: {}{}</li>", escape(r.part), escape(r.constraint),
                                    r.parts.empty() ? "" : " (" + escape(fmt::format("{}", fmt::join(r.parts, ", "))) + ")");
      }
      reasons_html += fmt::format("</ul><p>Most blamed by the gradient map: <code>{}</code> ({}).</p>", escape(diagnosis.most_blamed),
                                  diagnosis.agree ? "named by the planner" : "not named by the planner");
    }
    std::string counterfactual_html;
    if (options.counterfactuals && !s.feasible) {
      analysis::CounterfactualOptions co;
      co.robot = options.robot;
      const analysis::Counterfactual c = analysis::search_counterfactual(model, d.assembly, cache, co);
      entry["counterfactual"] = analysis::to_json(c);
      if (!c.moves.empty()) {
        const geometry::AssemblyGeometry after = geometry::derive_assembly_geometry(c.design, {}, &cache);
        RenderOptions before_view;
        before_view.view = RenderOptions::View::top;
        std::map<std::string, Eigen::Vector2d> total;
        for (const auto& m : c.moves) total[m.part] += m.translation_mm;
        for (const auto& [part, t] : total) {
          for (std::size_t p = 0; p < d.assembly.parts.size(); ++p) {
            if (d.assembly.parts[p].id == part) before_view.arrows.push_back({static_cast<int>(p), t});
          }
        }
        RenderOptions after_view;
        after_view.view = RenderOptions::View::top;
        write_png(side_by_side({render_assembly(geometry, before_view), render_assembly(after, after_view)}),
                  folder / (stem + "-counterfactual.png"));
        entry["images"].push_back(stem + "-counterfactual.png");
      }
      std::string moves;
      for (const auto& m : c.moves) moves += fmt::format("<code>{}</code> by ({:+.0f}, {:+.0f}) mm; ", escape(m.part), m.translation_mm.x(), m.translation_mm.y());
      if (c.verified && c.moves.empty()) {
        counterfactual_html = "<p>Counterfactual: none needed — the planner can assemble the design as it is (the flow's verdict is a false alarm).</p>";
      } else {
        counterfactual_html = fmt::format(
            "<p>Counterfactual: {} move(s), {:.0f} mm in all: {} log q {:.2f} → {:.2f}; planner: <b>{}</b>{}.</p>{}", c.moves.size(),
            c.total_mm, moves, c.log_q_before, c.log_q_after, escape(c.planner_status), c.verified ? " (verified)" : "",
            c.moves.empty() ? "" : img(stem + "-counterfactual.png", d.id + " before and after (top view)"));
      }
    }
    summary_designs.push_back(entry);
    sections += fmt::format(
        "<h2 id=\"{0}\">{0}</h2><p>log q = {1:.2f} (base {2:.2f}, log-det {3:.2f}) {4} δ = {5:.2f}: <span class=\"{6}\">{7}</span>{8}</p>"
        "<div class=\"grid\">{9}{10}</div>{11}{12}",
        escape(d.id), s.log_q, s.base, s.log_det, s.feasible ? "≥" : "<", model.delta, s.feasible ? "feasible" : "infeasible",
        s.feasible ? "predicted feasible" : "predicted infeasible",
        labelled[i] ? fmt::format(" — planner label: {}", feasible[i] ? "feasible" : "infeasible") : "",
        img(stem + ".png", d.id + " three-quarter and top view"), img(stem + "-gradient.png", d.id + " gradient map"), reasons_html,
        counterfactual_html);
    if (progress) progress(i + 1, designs.size());
  }

  // Summary figures.
  std::string figures;
  auto terms = [&](const Eigen::VectorXd& v, const std::string& name, const std::string& file, std::optional<double> marker) {
    std::vector<Series> series;
    if (classes) {
      Series f{"feasible", {}, {}, kFeasibleColour}, n{"infeasible", {}, {}, kInfeasibleColour};
      for (std::size_t i = 0; i < designs.size(); ++i) {
        if (labelled[i]) (feasible[i] ? f : n).values.push_back(v(static_cast<Eigen::Index>(i)));
      }
      series = {f, n};
    } else {
      series = {{"designs", std::vector<double>(v.data(), v.data() + v.size()), {}, kFeasibleColour}};
    }
    write_png(histogram_plot(series, {classes ? name + " by class" : name, name, "density"}, 30, marker, marker ? "δ" : ""), folder / file);
    figures += img(file, name + " histogram");
  };
  terms(flow_scores.log_q, "log q", "log_q.png", model.delta);
  terms(flow_scores.base, "base term log p(z)", "base.png", std::nullopt);
  terms(flow_scores.log_det, "log-det term", "log_det.png", std::nullopt);

  std::string table;
  if (evaluation) {
    const nlohmann::json metrics = analysis::evaluation_metrics(*evaluation);
    table = table_html(metrics);
    std::vector<bool> positive;
    for (const auto& r : evaluation->rows) positive.push_back(r.feasible);
    std::vector<Series> curves;
    int colour = 0;
    for (std::size_t c = 0; c < evaluation->classifiers.size(); ++c) {
      const auto curve = analysis::roc_curve(evaluation->classifiers[c].scores, positive);
      Series s{fmt::format("{} ({:.3f})", evaluation->classifiers[c].column, analysis::auroc(evaluation->classifiers[c].scores, positive)), {}, {}, colour++};
      for (const auto& p : curve) s.x.push_back(p.false_positive_rate), s.values.push_back(p.true_positive_rate);
      curves.push_back(s);
    }
    write_png(roc_plot(curves, {"ROC (legend: AUROC)", "false positive rate", "true positive rate"}), folder / "roc.png");
    figures += img("roc.png", "ROC curves");
  }
  if (designs.size() >= 8) {
    analysis::TsneOptions t;
    t.iterations = options.tsne_iterations;
    for (const auto& [space, x] : {std::pair<std::string, const Eigen::MatrixXd*>{"input", &embeddings}, {"latent", &flow_scores.latent}}) {
      const Eigen::MatrixXd map2d = analysis::tsne(*x, t);
      std::vector<Series> groups;
      if (classes) {
        Series f{"feasible", {}, {}, kFeasibleColour}, n{"infeasible", {}, {}, kInfeasibleColour};
        for (std::size_t i = 0; i < designs.size(); ++i) {
          if (!labelled[i]) continue;
          Series& g = feasible[i] ? f : n;
          g.x.push_back(map2d(static_cast<Eigen::Index>(i), 0));
          g.values.push_back(map2d(static_cast<Eigen::Index>(i), 1));
        }
        groups = {f, n};
      } else {
        Series all{"designs", {}, {}, kFeasibleColour};
        for (Eigen::Index i = 0; i < map2d.rows(); ++i) all.x.push_back(map2d(i, 0)), all.values.push_back(map2d(i, 1));
        groups = {all};
      }
      write_png(scatter_plot(groups, {"t-SNE of the " + space + " space", "t-SNE 1", "t-SNE 2"}), folder / ("tsne_" + space + ".png"));
      figures += img("tsne_" + space + ".png", "t-SNE " + space);
      const analysis::SimilarityMatrix sim = analysis::cosine_similarity(*x, feasible);
      write_png(heatmap_plot(sim.matrix, {fmt::format("cosine similarity, {} space (feasible first)", space), "samples", "cosine similarity"}, -1.0, 1.0,
                             classes ? std::optional<int>(static_cast<int>(sim.n_feasible)) : std::nullopt),
                folder / ("similarity_" + space + ".png"));
      figures += img("similarity_" + space + ".png", "similarity " + space);
    }
  }

  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.seconds_per_design = summary.seconds / static_cast<double>(designs.size());
  const std::string html = fmt::format(
      "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>feasiflow report</title><style>{}</style></head><body>"
      "<h1>feasiflow feasibility report</h1><p>{} designs: {} predicted feasible, {} predicted infeasible (δ = {:.2f} on log q).</p>"
      "<p id=\"image-status\">images not checked</p>{}<div class=\"grid\">{}</div>{}{}</body></html>\n",
      kStyle, designs.size(), summary.predicted_feasible, summary.predicted_infeasible, model.delta, table, figures, sections, kImageCheck);
  common::write_file_atomically(folder / "index.html", html);
  common::write_file_atomically(folder / "summary.json",
                                  nlohmann::json{{"designs", summary_designs}, {"delta", model.delta},
                                                 {"predicted_feasible", summary.predicted_feasible},
                                                 {"predicted_infeasible", summary.predicted_infeasible},
                                                 {"evaluation", evaluation ? analysis::evaluation_metrics(*evaluation) : nlohmann::json()},
                                                 {"seconds", summary.seconds}, {"seconds_per_design", summary.seconds_per_design}}
                                      .dump(2) + "\n");
  return summary;
}

}  // namespace feasiflow::reports
