#include "common/column_standardiser.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace feasiflow::common {

namespace {

constexpr double kNoSpread = 1e-12;  // relative to max(1, |mean|)

// The two passes over blocks [begin, end) of d columns.
template <typename Block>
ColumnStandardiser fit_blocks(const Block* begin, const Block* end, Eigen::Index d) {
  ColumnStandardiser s;
  s.mean = Eigen::RowVectorXd::Zero(d);
  s.std_dev = Eigen::RowVectorXd::Ones(d);
  s.without_spread.assign(static_cast<std::size_t>(d), false);
  double count = 0.0;
  for (const Block* b = begin; b != end; ++b) {
    if (b->cols() != d) throw std::invalid_argument("ColumnStandardiser::fit: blocks of different column counts");
    s.mean += b->colwise().sum();
    count += static_cast<double>(b->rows());
  }
  if (count == 0.0) return s;
  s.mean /= count;
  Eigen::RowVectorXd squares = Eigen::RowVectorXd::Zero(d);
  for (const Block* b = begin; b != end; ++b) squares += (b->rowwise() - s.mean).array().square().matrix().colwise().sum();
  for (Eigen::Index c = 0; c < d; ++c) {
    const double sd = std::sqrt(squares(c) / count);
    if (sd > kNoSpread * std::max(1.0, std::abs(s.mean(c)))) {
      s.std_dev(c) = sd;
    } else {
      s.without_spread[static_cast<std::size_t>(c)] = true;
    }
  }
  return s;
}

}  // namespace

ColumnStandardiser ColumnStandardiser::fit(const Eigen::MatrixXd& rows) { return fit_blocks(&rows, &rows + 1, rows.cols()); }

ColumnStandardiser ColumnStandardiser::fit(const std::vector<Eigen::MatrixXd>& blocks, Eigen::Index columns) {
  return fit_blocks(blocks.data(), blocks.data() + blocks.size(), columns);
}

Eigen::MatrixXd ColumnStandardiser::apply(const Eigen::MatrixXd& x) const {
  if (x.cols() != mean.size()) throw std::invalid_argument("ColumnStandardiser::apply: wrong number of columns");
  return ((x.rowwise() - mean).array().rowwise() / std_dev.array()).matrix();
}

}  // namespace feasiflow::common
