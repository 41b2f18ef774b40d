// Many pairs, each reference prepared once (batch.hpp).
#include "tpdm/batch.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <optional>

#include "csv.hpp"
#include "pair_structures.hpp"
#include "visit_order.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string read_text(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw_input_error(path, 0, "cannot open file (missing or unreadable)");
  std::string text;
  char buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) {
    text.append(buffer, n);
    if (text.size() > (std::size_t{1} << 30)) {
      std::fclose(f);
      throw_input_error(path, 0, "table larger than 1 GB");
    }
  }
  const bool failed = std::ferror(f);
  std::fclose(f);
  if (failed) throw_input_error(path, 0, "read error (is it a directory?)");
  return text;
}

MeshInfo info(const std::string& file, const Mesh& m) { return {file, m.vertex_count(), m.triangle_count()}; }

void add_unique(std::vector<std::string>& to, const std::vector<std::string>& from) {
  for (const std::string& w : from)
    if (std::find(to.begin(), to.end(), w) == to.end()) to.push_back(w);
}

}  // namespace

PairTable read_pair_table(const std::string& path, const std::vector<std::string>& required) {
  return parse_pair_table(read_text(path), path, std::filesystem::path(path).parent_path().string(), required);
}

PairTable parse_pair_table(std::string_view text, const std::string& path, const std::string& folder,
                           const std::vector<std::string>& required) {
  const std::vector<detail::CsvLine> lines = detail::parse_csv(text, path);
  if (lines.empty()) throw_input_error(path, 0, "empty table: no header");
  const std::vector<std::string>& header = lines[0].fields;
  std::vector<std::string> needed = {"reference", "distorted"};
  needed.insert(needed.end(), required.begin(), required.end());
  std::vector<int> column(needed.size(), -1);
  for (std::size_t k = 0; k < needed.size(); ++k) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == needed[k]) column[k] = static_cast<int>(i);
    if (column[k] < 0)
      throw_input_error(path, lines[0].line, "header lacks column '" + needed[k] + "'" + did_you_mean(needed[k], header));
  }
  PairTable t;
  std::vector<std::size_t> extra_index;
  for (std::size_t i = 0; i < header.size(); ++i)
    if (static_cast<int>(i) != column[0] && static_cast<int>(i) != column[1]) {
      t.extra_columns.push_back(header[i]);
      extra_index.push_back(i);
    }
  const std::filesystem::path base(folder);
  auto resolve = [&](const std::string& p) {
    const std::filesystem::path q(p);
    return (q.is_absolute() || base.empty() ? q : base / q).lexically_normal().string();
  };
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const detail::CsvLine& l = lines[r];
    if (l.fields.size() != header.size())
      throw_input_error(path, l.line, "expected " + std::to_string(header.size()) + " columns, found " +
                                          std::to_string(l.fields.size()));
    PairRow row;
    row.reference = resolve(l.fields[static_cast<std::size_t>(column[0])]);
    row.distorted = resolve(l.fields[static_cast<std::size_t>(column[1])]);
    if (l.fields[static_cast<std::size_t>(column[0])].empty() || l.fields[static_cast<std::size_t>(column[1])].empty())
      throw_input_error(path, l.line, "empty reference or distorted path");
    for (std::size_t i : extra_index) row.extra.push_back(l.fields[i]);
    row.line = l.line;
    t.rows.push_back(std::move(row));
  }
  if (t.rows.empty()) throw_input_error(path, 0, "empty table: no rows after the header");
  return t;
}

namespace {

// compare_pair on meshes as they are; `keys`: their triangles' numbers in
// the files (renumbered meshes; empty: their own indices).
PairResult compare_as_given(const Mesh& reference, const Mesh& distorted, const PairOptions& o,
                            const PreparedReference* prepared, std::span<const Index> ref_keys = {},
                            std::span<const Index> dist_keys = {}) {
  PairResult r;
  const auto start = Clock::now();
  // The connectivity and the triangle indices, built once for the metrics
  // that need them: the distorted mesh's index serves TPDM's matching, both
  // directions of Hausdorff/RMS and MSDM2's reverse direction.
  const bool tpdm = wants(o.metrics, MetricKind::tpdm);
  const bool distances = wants(o.metrics, MetricKind::hausdorff) || wants(o.metrics, MetricKind::rms);
  const bool msdm2 = wants(o.metrics, MetricKind::msdm2), fmpd = wants(o.metrics, MetricKind::fmpd);
  const bool index_again = distances || (msdm2 && o.msdm2.both_directions);
  // A prepared reference's connectivity (of this very mesh, neither cleaned
  // nor scaled) serves MSDM2 and FMPD too.
  const bool adopt = tpdm && prepared && &prepared->mesh() == &reference && (msdm2 || fmpd);
  // Renumbered meshes always: their triangles' keys (PairStructures) reach
  // the surface samples and MSDM2's matching through them.
  const bool keyed = !ref_keys.empty() || !dist_keys.empty();
  std::optional<detail::PairStructures> structures;
  if (keyed || adopt || int(tpdm && index_again) + int(distances) + int(msdm2) + int(fmpd) > 1)
    structures.emplace(reference, distorted, ref_keys, dist_keys);
  detail::PairStructures* shared = structures ? &*structures : nullptr;
  if (adopt) shared->adopt(reference, prepared->adjacency);
  if (tpdm) {
    const SurfaceIndex* index = shared && index_again ? shared->index(distorted) : nullptr;
    r.tpdm = prepared ? compare(*prepared, distorted, index) : compare(reference, distorted, o.compare, index);
    const std::vector<std::uint8_t> used = referenced_vertices(reference);
    r.ltpdm_summary = summarize(r.tpdm->ltpdm, used);
    if (!r.tpdm->distance.empty()) r.distance_summary = summarize(r.tpdm->distance, used);
    add_unique(r.warnings, r.tpdm->warnings);
  }
  if (distances) r.distances = detail::surface_distance(reference, distorted, o.sampling, shared);
  if (msdm2) {
    r.msdm2 = detail::msdm2(reference, distorted, o.msdm2, shared);
    add_unique(r.warnings, r.msdm2->warnings);
  }
  if (fmpd) r.fmpd = detail::fmpd(reference, distorted, o.fmpd, shared);
  r.seconds = since(start);
  return r;
}

// Per-vertex arrays of a renumbered pair's result in the files' vertex
// orders (`ref`, `dist`: new -> old; empty: as given).
void to_file_order(PairResult& r, std::span<const Index> ref, std::span<const Index> dist) {
  auto back = [](std::vector<double>& a, std::span<const Index> order) {
    if (!a.empty() && !order.empty()) a = detail::in_input_order(a, order);
  };
  if (r.tpdm)
    for (std::vector<double>* a : {&r.tpdm->ltpdm, &r.tpdm->ltd, &r.tpdm->rw_gamma, &r.tpdm->rw_kappa, &r.tpdm->distance})
      back(*a, ref);
  if (r.msdm2) back(r.msdm2->local, dist), back(r.msdm2->local_reverse, ref);
  if (r.fmpd) back(r.fmpd->local_reference, ref), back(r.fmpd->local_distorted, dist);
}

// A mesh renumbered in place (renumber_in_place) until restore(); if an
// exception leaves first, it is put back on the way out (and left as it is
// should that fail too: the pair has failed already).
class RenumberedInPlace {
 public:
  RenumberedInPlace(Mesh& mesh, std::span<const Index> order)
      : mesh_(mesh), order_(order), triangles_(detail::renumber_in_place(mesh, order)) {}
  ~RenumberedInPlace() {
    if (!restored_) try {
        detail::restore_order(mesh_, order_, triangles_);
      } catch (...) {
      }
  }
  RenumberedInPlace(const RenumberedInPlace&) = delete;
  RenumberedInPlace& operator=(const RenumberedInPlace&) = delete;
  std::span<const Index> triangle_order() const { return triangles_; }
  void restore() {
    detail::restore_order(mesh_, order_, triangles_);
    restored_ = true;
  }

 private:
  Mesh& mesh_;
  std::span<const Index> order_;
  std::vector<Index> triangles_;
  bool restored_ = false;
};

// A pair whose reference is renumbered by `order` (new -> old; its
// triangles' file order `ref_triangles`; `prepared`, may be null, of it):
// the distorted mesh renumbered in place too when it can be, and put back;
// every metric on the renumbered meshes, the per-vertex values back in the
// files' orders.
PairResult compare_distorted_in_place(const Mesh& reference, std::span<const Index> order,
                                      std::span<const Index> ref_triangles, Mesh& distorted, const PairOptions& o,
                                      const PreparedReference* prepared) {
  std::optional<RenumberedInPlace> d;
  if (detail::takes_reference_order(distorted, order.size())) d.emplace(distorted, order);
  const std::span<const Index> none;
  PairResult r = compare_as_given(reference, distorted, o, prepared, ref_triangles, d ? d->triangle_order() : none);
  to_file_order(r, order, d ? order : none);
  if (d) d->restore();
  return r;
}

// The same with a distorted mesh of the caller's that may not change: one
// that takes the reference's order is renumbered on a copy.
PairResult compare_renumbered(const detail::Renumbered& ref, const Mesh& distorted, const PairOptions& o,
                              const PreparedReference* prepared) {
  if (detail::takes_reference_order(distorted, ref.order.size())) {
    Mesh copy = distorted;
    return compare_distorted_in_place(ref.mesh, ref.order, ref.triangle_order, copy, o, prepared);
  }
  PairResult r = compare_as_given(ref.mesh, distorted, o, prepared, ref.triangle_order);
  to_file_order(r, ref.order, {});
  return r;
}

}  // namespace

PairResult compare_pair(const Mesh& reference, const Mesh& distorted, const PairOptions& o,
                        const PreparedReference* prepared) {
  // Vertices in no local order: the metrics on renumbered copies
  // (visit_order.hpp). A prepared reference is of the mesh as given: its
  // stages renumber alone.
  if (!prepared)
    if (const std::optional<detail::Renumbered> ref = detail::renumbered_reference(reference))
      return compare_renumbered(*ref, distorted, o, nullptr);
  return compare_as_given(reference, distorted, o, prepared);
}

PairResult compare_pair_in_place(Mesh& reference, Mesh& distorted, const PairOptions& o) {
  if (!detail::renumbers_reference(reference)) return compare_as_given(reference, distorted, o, nullptr);
  const std::vector<Index> order = detail::spatial_breadth_first_order(reference);
  RenumberedInPlace ref(reference, order);
  PairResult r = compare_distorted_in_place(reference, order, ref.triangle_order(), distorted, o, nullptr);
  ref.restore();
  return r;
}

struct PairReference::Impl {
  const Mesh* mesh;
  PairOptions options;
  std::optional<detail::Renumbered> renumbered;  // of a mesh in no local order
  std::unique_ptr<const PreparedReference> prepared;  // with MetricKind::tpdm
};

PairReference::PairReference(const Mesh& mesh, const PairOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->mesh = &mesh;
  impl_->options = options;
  impl_->renumbered = detail::renumbered_reference(mesh);
  if (wants(options.metrics, MetricKind::tpdm))
    impl_->prepared =
        std::make_unique<const PreparedReference>(impl_->renumbered ? impl_->renumbered->mesh : mesh, options.compare);
}

PairReference::~PairReference() = default;

const Mesh& PairReference::mesh() const { return *impl_->mesh; }

PairResult PairReference::compare(const Mesh& distorted) const {
  const Impl& i = *impl_;
  return i.renumbered ? compare_renumbered(*i.renumbered, distorted, i.options, i.prepared.get())
                      : compare_pair(*i.mesh, distorted, i.options, i.prepared.get());
}

PairResult PairReference::compare_in_place(Mesh& distorted) const {
  const Impl& i = *impl_;
  return i.renumbered ? compare_distorted_in_place(i.renumbered->mesh, i.renumbered->order, i.renumbered->triangle_order,
                                                   distorted, i.options, i.prepared.get())
                      : compare_pair(*i.mesh, distorted, i.options, i.prepared.get());
}

PairResult PairReference::compare_file(const std::string& path, const std::vector<std::string>& reference_warnings,
                                       std::unique_ptr<Mesh>* read) const {
  const auto start = Clock::now();
  PairResult r;
  std::unique_ptr<Mesh> dist;
  auto failed = [&](const std::string& message, ErrorCode code) {
    r = PairResult{};
    r.error = message;
    r.error_code = code;
  };
  try {
    ReadReport report;
    dist = std::make_unique<Mesh>(read_mesh(path, &report, impl_->options.read));
    r = compare_in_place(*dist);
    add_unique(r.warnings, reference_warnings);
    add_unique(r.warnings, report.warnings);
  } catch (const Error& e) {
    failed(e.what(), e.code());
  } catch (const std::bad_alloc&) {
    failed(path + ": out of memory", ErrorCode::insufficient_memory);
  }
  r.distorted = dist ? info(path, *dist) : MeshInfo{path, 0, 0};
  r.seconds = since(start);
  if (read) *read = std::move(dist);
  return r;
}

std::vector<PairResult> run_pairs(const std::vector<PairRow>& rows, const PairOptions& o, const PairRun& run) {
  // Grouped by reference, in the order of each reference's first row.
  std::map<std::string, std::size_t> first;
  for (std::size_t i = 0; i < rows.size(); ++i) first.emplace(rows[i].reference, i);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (!run.skip || !run.skip(i)) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return first[rows[x].reference] < first[rows[y].reference];
  });
  std::vector<PairResult> out(rows.size());
  std::string current;
  std::unique_ptr<Mesh> ref;
  ReadReport ref_report;
  std::string ref_error;
  ErrorCode ref_code = ErrorCode::internal;
  std::unique_ptr<const PairReference> held;  // of ref, made at its first row
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    const PairRow& row = rows[i];
    if (run.progress) run.progress(k, order.size(), row);
    PairResult& r = out[i];
    const auto start = Clock::now();
    std::unique_ptr<Mesh> dist;
    bool held_ready = false;  // the reference read and prepared
    try {
      if (current != row.reference || (!ref && ref_error.empty())) {
        // The next reference: the last one's memory goes first.
        held.reset();
        ref.reset();
        ref_error.clear();
        current = row.reference;
        try {
          ref = std::make_unique<Mesh>(read_mesh(row.reference, &ref_report, o.read));
        } catch (const Error& e) {
          ref_error = e.what();
          ref_code = e.code();
        }
      }
      if (!ref_error.empty()) throw Error(ref_code, ref_error);  // every row of a bad reference says so
      if (!held) held = std::make_unique<const PairReference>(*ref, o);
      held_ready = true;
    } catch (const Error& e) {
      r = PairResult{};
      r.error = e.what();
      r.error_code = e.code();
    } catch (const std::bad_alloc&) {
      r = PairResult{};
      r.error = row.distorted + ": out of memory";
      r.error_code = ErrorCode::insufficient_memory;
    }
    if (held_ready)
      r = held->compare_file(row.distorted, ref_report.warnings, &dist);  // sets r.distorted
    else
      r.distorted = {row.distorted, 0, 0};
    r.reference = ref ? info(row.reference, *ref) : MeshInfo{row.reference, 0, 0};
    r.seconds = since(start);  // the reference's reading and preparing included
    if (run.done) run.done(i, r, ref.get(), dist.get());
    if (!run.keep_per_vertex && r.tpdm) {
      CompareResult& c = *r.tpdm;
      for (std::vector<double>* a : {&c.ltpdm, &c.ltd, &c.rw_gamma, &c.rw_kappa, &c.distance}) {
        a->clear();
        a->shrink_to_fit();
      }
    }
    if (!run.keep_per_vertex) {
      if (r.msdm2) r.msdm2->local = {}, r.msdm2->local_reverse = {};
      if (r.fmpd) r.fmpd->local_reference = {}, r.fmpd->local_distorted = {};
    }
  }
  return out;
}

}  // namespace tpdm
