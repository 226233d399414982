#include "render/distribution.h"

#include <algorithm>
#include <stdexcept>

namespace pmj {

namespace {

constexpr float below_one = 0x1.fffffep-1f;

std::vector<Distribution1D> make_rows(std::span<const float> values, size_t width, size_t height) {
  if (width == 0 || height == 0 || values.size() != width * height)
    throw std::invalid_argument("Distribution2D: the values do not fill a width x height grid");
  std::vector<Distribution1D> rows;
  rows.reserve(height);
  for (size_t y = 0; y < height; ++y) rows.emplace_back(values.subspan(y * width, width));
  return rows;
}

std::vector<float> integrals(const std::vector<Distribution1D>& rows) {
  std::vector<float> out;
  for (const Distribution1D& row : rows) out.push_back(float(row.integral()));
  return out;
}

}  // namespace

Distribution1D::Distribution1D(std::span<const float> values) : values_(values.begin(), values.end()) {
  if (values_.empty()) throw std::invalid_argument("Distribution1D: no values");
  double sum = 0;
  for (double v : values_) {
    if (!(v >= 0) || v > 1e300) throw std::invalid_argument("Distribution1D: a value is negative or not finite");
    sum += v;
  }
  if (!(sum > 0)) std::fill(values_.begin(), values_.end(), 1.0), sum = double(values_.size());
  integral_ = sum / double(values_.size());
  cdf_.resize(values_.size() + 1);
  double running = 0;
  for (size_t i = 0; i < values_.size(); ++i) cdf_[i + 1] = (running += values_[i]) / sum;
  cdf_.back() = 1.0;
}

float Distribution1D::sample(float u, size_t& piece) const {
  // The piece with cdf[piece] <= u < cdf[piece + 1], which is never empty.
  piece = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), double(u)) - cdf_.begin());
  piece = std::clamp<size_t>(piece, 1, values_.size()) - 1;
  const double within = (double(u) - cdf_[piece]) / (cdf_[piece + 1] - cdf_[piece]);
  return std::min(float((double(piece) + std::clamp(within, 0.0, 1.0)) / double(values_.size())), below_one);
}

Distribution2D::Distribution2D(std::span<const float> values, size_t width, size_t height)
    : width_(width), height_(height), rows_(make_rows(values, width, height)), marginal_(integrals(rows_)) {}

Point2 Distribution2D::sample(Point2 u, float& pdf) const {
  size_t row, column;
  const float y = marginal_.sample(u.y, row);
  const float x = rows_[row].sample(u.x, column);
  pdf = marginal_.pdf(row) * rows_[row].pdf(column);
  return {x, y};
}

float Distribution2D::pdf(Point2 p) const {
  const size_t row = std::min(size_t(p.y * float(height_)), height_ - 1);
  const size_t column = std::min(size_t(p.x * float(width_)), width_ - 1);
  return marginal_.pdf(row) * rows_[row].pdf(column);
}

}  // namespace pmj
