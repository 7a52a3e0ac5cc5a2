#include "triangulation.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <libqhull_r/qhull_ra.h>

namespace surge::detail {
namespace {

// Qhull's messages (errors, warnings) are written here and thrown away, so a degenerate
// group prints nothing. POSIX open_memstream; falls back to a temporary file.
class DiscardStream {
 public:
  DiscardStream() {
    file_ = open_memstream(&buffer_, &size_);
    if (file_ == nullptr) file_ = std::tmpfile();
  }
  ~DiscardStream() {
    if (file_ != nullptr) std::fclose(file_);
    std::free(buffer_);
  }
  DiscardStream(const DiscardStream&) = delete;
  DiscardStream& operator=(const DiscardStream&) = delete;
  FILE* get() const { return file_; }

 private:
  FILE* file_ = nullptr;
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
};

// One Qhull instance, freed on every path (Qhull's own errors return through its setjmp
// inside qh_new_qhull, so no C++ frame is jumped over).
class QhullInstance {
 public:
  explicit QhullInstance(FILE* errors) : qh_(std::make_unique<qhT>()) { qh_zero(qh_.get(), errors); }
  ~QhullInstance() {
    qh_freeqhull(qh_.get(), !qh_ALL);
    int currentLong = 0, totalLong = 0;
    qh_memfreeshort(qh_.get(), &currentLong, &totalLong);
  }
  QhullInstance(const QhullInstance&) = delete;
  QhullInstance& operator=(const QhullInstance&) = delete;
  qhT* get() const { return qh_.get(); }

 private:
  std::unique_ptr<qhT> qh_;
};

// Twice the signed area, in double from the float input.
double orientation(const double* p, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  const double abx = p[2 * b] - p[2 * a], aby = p[2 * b + 1] - p[2 * a + 1];
  const double acx = p[2 * c] - p[2 * a], acy = p[2 * c + 1] - p[2 * a + 1];
  return abx * acy - aby * acx;
}

bool allCollinear(const double* p, std::size_t n) {
  // p[0] and the point farthest from it span the line; any point off it means 2D.
  std::size_t far = 0;
  double farDistance = 0.0;
  for (std::size_t i = 1; i < n; ++i) {
    const double dx = p[2 * i] - p[0], dy = p[2 * i + 1] - p[1];
    const double d = dx * dx + dy * dy;
    if (d > farDistance) farDistance = d, far = i;
  }
  if (far == 0) return true;  // All coincide.
  for (std::size_t i = 1; i < n; ++i) {
    if (orientation(p, 0, static_cast<std::uint32_t>(far), static_cast<std::uint32_t>(i)) != 0.0) return false;
  }
  return true;
}

}  // namespace

std::vector<std::array<std::uint32_t, 3>> delaunayTriangles(std::span<const float> x, std::span<const float> y,
                                                            DelaunayStatus* status) {
  std::vector<std::array<std::uint32_t, 3>> triangles;
  auto report = [&](DelaunayStatus s) {
    if (status != nullptr) *status = s;
    return std::move(triangles);
  };
  const std::size_t count = std::min(x.size(), y.size());

  // Finite points only, centred on their mean (the lifted coordinate x^2 + y^2 then keeps
  // its precision far from the origin). `source` maps Qhull's point ids back to indices.
  std::vector<std::uint32_t> source;
  source.reserve(count);
  double meanX = 0.0, meanY = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      source.push_back(static_cast<std::uint32_t>(i));
      meanX += x[i];
      meanY += y[i];
    }
  }
  const std::size_t n = source.size();
  if (n < 3) return report(DelaunayStatus::kDegenerate);
  if (n > static_cast<std::size_t>(INT_MAX)) return report(DelaunayStatus::kQhullError);  // Qhull counts in int.
  meanX /= static_cast<double>(n);
  meanY /= static_cast<double>(n);
  std::vector<coordT> points(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    points[2 * k] = static_cast<double>(x[source[k]]) - meanX;
    points[2 * k + 1] = static_cast<double>(y[source[k]]) - meanY;
  }
  // Qhull would report a flat initial simplex; check first so the common case is quiet and cheap.
  if (allCollinear(points.data(), n)) return report(DelaunayStatus::kDegenerate);

  DiscardStream errors;
  if (errors.get() == nullptr) return report(DelaunayStatus::kQhullError);
  QhullInstance instance(errors.get());
  qhT* qh = instance.get();
  char options[] = "qhull d Qt Qbb Qz";
  const int exitCode =
      qh_new_qhull(qh, 2, static_cast<int>(n), points.data(), False, options, nullptr, errors.get());
  if (exitCode == qh_ERRsingular) return report(DelaunayStatus::kDegenerate);
  if (exitCode != 0) return report(DelaunayStatus::kQhullError);

  for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr; facet = facet->next) {
    if (facet->upperdelaunay || facet->visible) continue;
    setT* vertices = facet->vertices;
    if (vertices == nullptr || qh_setsize(qh, vertices) != 3) continue;
    std::array<std::uint32_t, 3> t{};
    bool valid = true;
    for (int k = 0; k < 3; ++k) {
      const auto* vertex = static_cast<vertexT*>(vertices->e[k].p);
      const int id = qh_pointid(qh, vertex->point);
      if (id < 0 || static_cast<std::size_t>(id) >= n) {  // Qz's point at infinity, or unknown.
        valid = false;
        break;
      }
      t[k] = static_cast<std::uint32_t>(id);
    }
    if (!valid) continue;
    const double area2 = orientation(points.data(), t[0], t[1], t[2]);
    if (area2 == 0.0) continue;
    if (area2 < 0.0) std::swap(t[1], t[2]);
    for (std::uint32_t& v : t) v = source[v];
    // Smallest index first; a rotation keeps the orientation.
    while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
    triangles.push_back(t);
  }

  auto sortedTriple = [](const std::array<std::uint32_t, 3>& t) {
    // t[0] is already the smallest.
    return std::array<std::uint32_t, 3>{t[0], std::min(t[1], t[2]), std::max(t[1], t[2])};
  };
  std::sort(triangles.begin(), triangles.end(),
            [&](const auto& l, const auto& r) { return sortedTriple(l) < sortedTriple(r); });
  return report(DelaunayStatus::kOk);
}

}  // namespace surge::detail
