// tpdm_bench: wall time of every stage of TPDM, peak memory and throughput on
// generated meshes of 10k to 4M vertices; the growth of the curvature stage
// with the ball population; scaling at a fixed population; thread speed-up;
// a picture of a 1M-triangle map; vertices of very high valence.
// Not a test: run it by hand (README, "Benchmark").
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bumpy_torus.hpp"
#include "ball_walk.hpp"  // internal: the curvature sweep times the walk alone
#include "tpdm/tpdm.hpp"

using namespace tpdm;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

template <class F>
double timed(F&& f) {
  const auto t = Clock::now();
  f();
  return since(t);
}

// The fastest of n runs: on a shared machine a run can be 10-40% slower
// than the next for reasons of its own.
template <class F>
double min_timed(int n, F&& f) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) best = std::min(best, timed(f));
  return best;
}

// The peak resident memory of this process since it was started (VmHWM):
// the ru_maxrss that wait4 gives for a child also counts the resident memory
// of the parent that spawned it, up to the exec.
double own_peak_mb() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  double kb = -1;
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, "VmHWM:", 6) == 0) kb = std::atof(line + 6);
  std::fclose(f);
  return kb / 1024.0;
}

// Runs `tpdm_bench --child-compare REF DIST MAP RATIO` (compare_files in a fresh
// process, as `tpdm compare` runs: its own memory, no thread pool inherited
// through fork); returns its JSON, with its own peak resident memory.
json in_child(const std::string& ref_path, const std::string& dist_path, const std::string& map_path,
              double radius_ratio = 0) {
  int fd[2];
  if (pipe(fd) != 0) return {{"error", "pipe"}};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fd[0]);
  std::string self = "/proc/self/exe", mode = "--child-compare";
  std::string ratio = std::to_string(radius_ratio);
  std::vector<char*> args = {self.data(), mode.data(), const_cast<char*>(ref_path.c_str()),
                             const_cast<char*>(dist_path.c_str()), const_cast<char*>(map_path.c_str()), ratio.data(),
                             nullptr};
  pid_t pid = 0;
  const int err = posix_spawn(&pid, self.c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fd[1]);
  if (err != 0) {
    close(fd[0]);
    return {{"error", "spawn"}};
  }
  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  json j = text.empty() ? json{{"error", "child failed"}} : json::parse(text);
  if (!j.contains("peak_memory_mb") || !(j["peak_memory_mb"].get<double>() > 0))
    j["peak_memory_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  return j;
}

json stages(const StageSeconds& s) {
  return {{"adjacency", s.adjacency},     {"curvature_reference", s.curvature_reference},
          {"curvature_distorted", s.curvature_distorted}, {"roughness", s.roughness},
          {"matching", s.matching},       {"distance", s.distance},
          {"components", s.components},   {"pooling", s.pooling}};
}

// End to end from files, as `tpdm compare REF DIST --map MAP` does it.
json compare_files(const std::string& ref_path, const std::string& dist_path, const std::string& map_path,
                   double radius_ratio = 0) {
  json j;
  const auto start = Clock::now();
  Mesh ref, dist;
  j["read"] = timed([&] {  // both files at once, as the command reads them
    MeshPair pair = read_mesh_pair(ref_path, dist_path);
    ref = std::move(pair.first);
    dist = std::move(pair.second);
  });
  CompareResult r;
  PairOptions o;  // TPDM alone, through compare_pair as the command (a pair in no local order renumbered once)
  if (radius_ratio > 0) o.compare.radius_ratio = radius_ratio;
  j["compare"] = timed([&] { r = std::move(*compare_pair(ref, dist, o).tpdm); });
  j["write_map"] = timed([&] { write_distance_map(ref, r.ltpdm, 0, r.ltpdm_max, map_path); });
  j["end_to_end"] = since(start);
  j["stages"] = stages(r.seconds);
  j["tpdm"] = r.tpdm;
  j["mean_ball_vertices"] = r.mean_ball_vertices;
  j["vertices"] = ref.points.size();
  return j;
}

// The benchmark's distorted mesh: a copy with noise of amplitude 0.0002
// along the normals (the same connectivity).
Mesh with_noise(const Mesh& ref) {
  NoiseOptions noise;
  noise.amplitude = 0.0002;
  return add_noise(ref, noise);
}

// The noisy copy's positions where x lies in the last tenth of the box, the
// reference's elsewhere: a local distortion (7% of the vertices move), whose
// distorted curvature keeps the reference's balls out of its reach.
Mesh with_local_noise(const Mesh& ref, const Mesh& noisy) {
  const BoundingBox box = bounding_box(ref);
  const double cut = box.max[0] - 0.1 * (box.max[0] - box.min[0]);
  Mesh out = ref;
  for (std::size_t v = 0; v < ref.points.size(); ++v)
    if (ref.points[v][0] > cut) out.points[v] = noisy.points[v];
  return out;
}

// The pair as a tool that writes its vertices and triangles in another order
// would store it: both meshes with the same shuffle of each (a fixed seed).
std::pair<Mesh, Mesh> shuffled_pair(const Mesh& ref, const Mesh& noisy) {
  std::vector<Index> perm(ref.points.size()), to_new(ref.points.size());
  for (std::size_t v = 0; v < perm.size(); ++v) perm[v] = static_cast<Index>(v);
  std::mt19937_64 rng(17);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<std::size_t> faces(ref.triangles.size());
  for (std::size_t f = 0; f < faces.size(); ++f) faces[f] = f;
  std::shuffle(faces.begin(), faces.end(), rng);
  std::pair<Mesh, Mesh> out;
  for (auto [from, to] : {std::pair{&ref, &out.first}, std::pair{&noisy, &out.second}}) {
    to->points.resize(perm.size());
    for (std::size_t k = 0; k < perm.size(); ++k) to->points[k] = from->points[perm[k]], to_new[perm[k]] = Index(k);
    for (std::size_t f : faces) {
      const Triangle& t = from->triangles[f];
      to->triangles.push_back({to_new[t[0]], to_new[t[1]], to_new[t[2]]});
    }
  }
  return out;
}

// Mean ball population, from 2000 vertices spread over the mesh.
double mean_ball(const Mesh& m, double ratio) {
  const Adjacency adj = build_adjacency(m);
  const BallData data = ball_data(m, adj);
  BallWorkspace ws(m.points.size());
  const std::size_t step = std::max<std::size_t>(1, m.points.size() / 2000);
  double s = 0, n = 0;
  for (std::size_t v = 0; v < m.points.size(); v += step, ++n)
    s += static_cast<double>(curvature_tensor_at(m, adj, data, static_cast<Index>(v), ratio * box_diagonal(m), ws).vertices);
  return s / n;
}

// Radius ratio that gives about `target` vertices per ball (population ~ ratio^2).
double ratio_for(const Mesh& m, double target) {
  double ratio = 0.005;
  for (int it = 0; it < 2; ++it) ratio *= std::sqrt(target / mean_ball(m, ratio));
  return ratio;
}

std::vector<std::size_t> parse_sizes(const std::string& s) {
  std::vector<std::size_t> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    double mult = 1;
    if (!item.empty() && (item.back() == 'k' || item.back() == 'M')) {
      mult = item.back() == 'k' ? 1e3 : 1e6;
      item.pop_back();
    }
    out.push_back(static_cast<std::size_t>(std::stod(item) * mult));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  restart_with_huge_pages(argv);  // as the tpdm command does
  if (argc == 6 && std::string(argv[1]) == "--child-compare") {
    std::string out;
    try {
      json j = compare_files(argv[2], argv[3], argv[4], std::atof(argv[5]));
      j["peak_memory_mb"] = own_peak_mb();
      out = j.dump();
    } catch (const std::exception& e) {
      out = json{{"error", e.what()}}.dump();
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    return 0;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are measured
  std::string sizes_arg = "10k,100k,1M,4M", json_path, dir = (std::filesystem::temp_directory_path() / "tpdm_bench").string();
  std::size_t sweep_size = 1000000, retri_max = 1000000;
  std::string scaling_arg = "100k,4M";
  bool sweep = true, scaling = true, threads_check = true, render = true, hubs = true, other_metrics = true;
  bool distances = true, many_pairs = true, largest = false;
  std::string distance_arg = "250k,1M", prepared_arg = "50k,1M";
  std::size_t largest_size = 10000000;
  std::size_t metrics_size = 1000000;
  std::size_t hub_size = 200000;
  int repeats = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--sizes") sizes_arg = next();
    else if (a == "--json") json_path = next();
    else if (a == "--dir") dir = next();
    else if (a == "--sweep-size") sweep_size = parse_sizes(next()).at(0);
    else if (a == "--retriangulated-max") retri_max = parse_sizes(next()).at(0);
    else if (a == "--scaling-sizes") scaling_arg = next();
    else if (a == "--no-sweep") sweep = false;
    else if (a == "--no-scaling") scaling = false;
    else if (a == "--no-threads") threads_check = false;
    else if (a == "--no-render") render = false;
    else if (a == "--no-hubs") hubs = false;
    else if (a == "--no-metrics") other_metrics = false;
    else if (a == "--metrics-size") metrics_size = parse_sizes(next()).at(0);
    else if (a == "--only-metrics") sizes_arg.clear(), sweep = scaling = threads_check = render = hubs = distances = many_pairs = false;
    else if (a == "--no-distances") distances = false;
    else if (a == "--distance-sizes") distance_arg = next();
    else if (a == "--no-prepared") many_pairs = false;
    else if (a == "--prepared-sizes") prepared_arg = next();
    else if (a == "--largest") largest = true, largest_size = parse_sizes(next()).at(0);
    else if (a == "--only-speed2") sizes_arg.clear(), sweep = scaling = threads_check = render = hubs = other_metrics = false;
    else if (a == "--hub-size") hub_size = parse_sizes(next()).at(0);
    else if (a == "--only-render-hubs") sizes_arg.clear(), sweep = scaling = threads_check = false;
    else if (a == "--repeats") repeats = std::max(1, std::atoi(next().c_str()));
    else {
      std::printf("usage: tpdm_bench [--sizes 10k,100k,1M,4M] [--json OUT] [--dir TMP] [--sweep-size 1M]\n"
                  "                  [--retriangulated-max 1M] (largest size also compared re-triangulated)\n"
                  "                  [--scaling-sizes 100k,4M] [--no-sweep] [--no-scaling] [--no-threads]\n"
                  "                  [--repeats 3] (curvature timings of the sweep, scaling and thread check: min of N)\n"
                  "                  [--no-render] [--no-hubs] [--hub-size 200k] [--only-render-hubs]\n"
                  "                  [--no-metrics] [--metrics-size 1M] [--only-metrics] (MSDM2 and FMPD)\n"
                  "                  [--no-distances] [--distance-sizes 250k,1M] (Hausdorff and RMS against TPDM)\n"
                  "                  [--no-prepared] [--prepared-sizes 50k,1M] (per pair with a prepared reference)\n"
                  "                  [--largest 10M] (a pair of that size at the 1M pair's ball population)\n"
                  "                  [--only-speed2] (sections 8 to 10 alone)\n");
      return a == "--help" ? 0 : 2;
    }
  }
  std::filesystem::create_directories(dir);
  const int threads = thread_count();
  json report = {{"threads", threads}, {"repeats", repeats}, {"sizes", json::array()}};
  std::printf("tpdm_bench: %d threads, files in %s\n\n", threads, dir.c_str());

  // 1. Every stage, per size, end to end from binary PLY files.
  if (!sizes_arg.empty())
    std::printf("%9s %6s %7s %7s %7s %7s %7s %7s %7s %7s %8s %8s %9s %8s\n", "vertices", "ball", "read", "curv_r",
              "curv_d", "rough", "match", "dist", "comp", "map", "compare", "total", "Mvert/s", "peak_MB");
  for (std::size_t n : sizes_arg.empty() ? std::vector<std::size_t>{} : parse_sizes(sizes_arg)) {
    const std::string ref_path = dir + "/ref.ply", dist_path = dir + "/dist.ply", retri_path = dir + "/retri.ply",
                      local_path = dir + "/local.ply", sref_path = dir + "/shuffled_ref.ply",
                      sdist_path = dir + "/shuffled_dist.ply";
    json size = {{"requested", n}};
    {
      const Mesh ref = bench::bumpy_torus_of_size(n);
      size["write_ply"] = timed([&] { write_mesh(ref, ref_path); });
      const Mesh noisy_copy = with_noise(ref);
      write_mesh(noisy_copy, dist_path);
      write_mesh(with_local_noise(ref, noisy_copy), local_path);
      {
        const auto [sref, sdist] = shuffled_pair(ref, noisy_copy);
        write_mesh(sref, sref_path);
        write_mesh(sdist, sdist_path);
      }
      write_mesh(bench::bumpy_torus_of_size(n, 1.1, 0.37), retri_path);
      if (n <= 1000000) {
        write_mesh(ref, dir + "/ref.obj");
        write_mesh(ref, dir + "/ref.off");
        size["read_obj"] = timed([&] { read_mesh(dir + "/ref.obj"); });
        size["read_off"] = timed([&] { read_mesh(dir + "/ref.off"); });
      }
    }
    json noisy = in_child(ref_path, dist_path, dir + "/map.ply");
    json retri = n <= retri_max ? in_child(ref_path, retri_path, dir + "/map.ply") : json{{"skipped", true}};
    json local = in_child(ref_path, local_path, dir + "/map.ply");
    json shuffled = in_child(sref_path, sdist_path, dir + "/map.ply");
    size["noise"] = noisy;
    size["retriangulated"] = retri;
    size["local_noise"] = local;
    size["shuffled"] = shuffled;
    for (const json* j : {&noisy, &retri, &local, &shuffled}) {
      if (j->contains("skipped")) continue;
      if (j->contains("error")) {
        std::printf("%9zu error: %s\n", n, (*j)["error"].get<std::string>().c_str());
        continue;
      }
      const json& s = (*j)["stages"];
      const double total = (*j)["end_to_end"];
      std::printf("%9zu %6.1f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %8.3f %8.3f %9.3f %8.0f %s\n",
                  (*j)["vertices"].get<std::size_t>(), (*j)["mean_ball_vertices"].get<double>(),
                  (*j)["read"].get<double>(),
                  s["curvature_reference"].get<double>(), s["curvature_distorted"].get<double>(),
                  s["roughness"].get<double>(), s["matching"].get<double>(), s["distance"].get<double>(),
                  s["components"].get<double>(), (*j)["write_map"].get<double>(), (*j)["compare"].get<double>(), total,
                  (*j)["vertices"].get<double>() / total / 1e6, (*j)["peak_memory_mb"].get<double>(),
                  j == &noisy     ? "noise"
                  : j == &retri   ? "re-triangulated"
                  : j == &local   ? "noise in a region"
                                  : "noise, vertices and triangles in shuffled order");
    }
    if (size.contains("read_obj"))
      std::printf("%9s ascii read: OBJ %.3f s, OFF %.3f s; binary PLY write %.3f s\n", "",
                  size["read_obj"].get<double>(), size["read_off"].get<double>(), size["write_ply"].get<double>());
    report["sizes"].push_back(size);
  }

  // 2. Curvature stage against the ball population, at a fixed size.
  if (sweep) {
    const Mesh m = bench::bumpy_torus_of_size(sweep_size);
    // The curvature stage as compare times it: the connectivity is built before (its own stage).
    const Adjacency adj = build_adjacency(m);
    std::printf("\ncurvature stage, %zu vertices, against the ball population\n%10s %8s %9s %12s\n", m.points.size(),
                "ratio", "ball", "seconds", "us/vertex");
    json rows = json::array();
    for (double target : {10.0, 30.0, 90.0, 300.0}) {
      const double ratio = ratio_for(m, target);
      CurvatureField f;
      const double s = min_timed(repeats, [&] { f = curvature_tensors(m, adj, ratio * box_diagonal(m)); });
      double ball = 0;
      for (auto b : f.ball_size) ball += b;
      ball /= static_cast<double>(f.size());
      std::printf("%10.5f %8.1f %9.3f %12.3f\n", ratio, ball, s, 1e6 * s / static_cast<double>(m.points.size()));
      rows.push_back({{"radius_ratio", ratio}, {"ball", ball}, {"seconds", s}});
    }
    report["ball_sweep"] = {{"vertices", m.points.size()}, {"rows", rows}};
  }

  // 3. Time per vertex at a fixed ball population (~90) across sizes.
  if (scaling) {
    std::printf("\nfixed ball population (~90 vertices): time per vertex\n%10s %8s %10s %12s %12s %12s\n",
                "vertices", "ball", "ratio", "adjac. us/v", "curv us/v", "compare us/v");
    json rows = json::array();
    for (std::size_t n : parse_sizes(scaling_arg)) {
      const Mesh ref = bench::bumpy_torus_of_size(n), dist = with_noise(ref);
      CompareOptions o;
      o.radius_ratio = ratio_for(ref, 90);
      CurvatureField f;
      Adjacency adj;
      const double sa = timed([&] { adj = build_adjacency(ref); });
      const double sc = min_timed(repeats, [&] { f = curvature_tensors(ref, adj, o.radius_ratio * box_diagonal(ref)); });
      CompareResult r;
      const double st = timed([&] { r = compare(ref, dist, o); });
      const double nv = static_cast<double>(ref.points.size());
      std::printf("%10zu %8.1f %10.5f %12.3f %12.3f %12.3f\n", ref.points.size(), r.mean_ball_vertices, o.radius_ratio,
                  1e6 * sa / nv, 1e6 * sc / nv, 1e6 * st / nv);
      rows.push_back({{"vertices", ref.points.size()}, {"ball", r.mean_ball_vertices}, {"radius_ratio", o.radius_ratio},
                      {"adjacency_seconds", sa}, {"curvature_seconds", sc}, {"compare_seconds", st}});
    }
    report["fixed_population"] = rows;
  }

  // 4. Threads: curvature speed-up and identical results.
  if (threads_check && threads > 1) {
    const Mesh ref = bench::bumpy_torus_of_size(sweep_size), dist = with_noise(ref);
    const double radius = 0.005 * box_diagonal(ref);
    const Adjacency adj = build_adjacency(ref);
    // 1 and all threads in turn, `repeats` times: the minimum of each.
    double one = std::numeric_limits<double>::infinity(), many = one;
    for (int k = 0; k < repeats; ++k) {
      set_thread_count(1);
      one = std::min(one, timed([&] { curvature_tensors(ref, adj, radius); }));
      set_thread_count(threads);
      many = std::min(many, timed([&] { curvature_tensors(ref, adj, radius); }));
    }
    set_thread_count(1);
    const CompareResult r1 = compare(ref, dist);
    set_thread_count(threads);
    const CompareResult rn = compare(ref, dist);
    const bool same = r1.tpdm == rn.tpdm && r1.ltpdm == rn.ltpdm;
    std::printf("\ncurvature stage, %zu vertices: 1 thread %.3f s, %d threads %.3f s, speed-up %.2fx; "
                "TPDM %s (%.17g)\n",
                ref.points.size(), one, threads, many, one / many, same ? "bitwise identical" : "DIFFERS",
                rn.tpdm);
    report["threads_check"] = {{"vertices", ref.points.size()}, {"one_thread", one}, {"threads", threads},
                               {"many_threads", many}, {"identical", same}, {"repeats", repeats}};
  }

  // 5. A picture: a map of 1M triangles at 1024x1024 (issue 15), and the
  // side by side of three such panels; the PNG encoding on its own.
  if (render) {
    const Mesh m = bench::bumpy_torus_of_size(500000);
    std::vector<double> values(m.points.size());
    for (std::size_t v = 0; v < values.size(); ++v)
      values[v] = std::abs(std::sin(7 * m.points[v].x()) * std::cos(5 * m.points[v].y()));
    RenderOptions o;
    o.title = "bench";
    Image img;
    const double map = min_timed(repeats, [&] { img = render_map(m, values, o); });
    std::string png;
    const double encode = min_timed(repeats, [&] { png = encode_png(img); });
    const double side = min_timed(repeats, [&] { img = render_side_by_side(m, m, values, o); });
    o.view = View::all;
    const double grid = min_timed(repeats, [&] { img = render_map(m, values, o); });
    std::printf("\npicture of %zu triangles at %dx%d (supersampled %dx): map %.3f s, PNG encoding %.3f s (%zu kB), "
                "side by side %.3f s, grid of views %.3f s\n",
                m.triangles.size(), o.width, o.height, o.supersample, map, encode, png.size() / 1024, side, grid);
    report["render"] = {{"triangles", m.triangles.size()}, {"width", o.width}, {"height", o.height},
                        {"map_seconds", map}, {"png_seconds", encode}, {"side_by_side_seconds", side},
                        {"grid_seconds", grid}};
  }

  // 6. Vertices of very high valence (issue 19): an n-gon (ear cut on
  // reading) and a fan of n triangles around one vertex, each against itself;
  // both are planes (every ball flat: T = 0 from a walk that only counts), so
  // also the fan as a cone (hub raised by half the radius), where every ball
  // is clipped in full (about 900 cut triangles and border edges per ball).
  if (hubs) {
    const int n = static_cast<int>(hub_size);
    std::string gon = "OFF\n" + std::to_string(n) + " 1 0\n";
    std::string fan = "OFF\n" + std::to_string(n + 1) + " " + std::to_string(n) + " 0\n0 0 0\n";
    for (int i = 0; i < n; ++i) {
      char p[64];
      std::snprintf(p, sizeof p, "%.17g %.17g 0\n", std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
      gon += p;
      fan += p;
    }
    gon += std::to_string(n);
    for (int i = 0; i < n; ++i) gon += " " + std::to_string(i);
    gon += "\n";
    for (int i = 0; i < n; ++i) fan += "3 0 " + std::to_string(1 + i) + " " + std::to_string(1 + (i + 1) % n) + "\n";
    std::string cone = fan;
    cone.replace(cone.find("\n0 0 0\n"), 7, "\n0 0 0.5\n");
    json rows = json::array();
    std::printf("\nvertices of high valence, each mesh against itself\n%10s %10s %10s %10s %10s\n", "mesh", "vertices",
                "ball", "read", "compare");
    for (const auto& [name, text] : {std::pair{"n-gon", &gon}, std::pair{"fan", &fan}, std::pair{"cone", &cone}}) {
      Mesh m;
      const double read = timed([&] { m = parse_mesh(*text, MeshFormat::off, "hub.off"); });
      CompareResult r;
      const double c = timed([&] { r = compare(m, m); });
      std::printf("%10s %10zu %10.1f %10.3f %10.3f\n", name, m.points.size(), r.mean_ball_vertices, read, c);
      rows.push_back({{"mesh", name}, {"vertices", m.points.size()}, {"ball", r.mean_ball_vertices},
                      {"read_seconds", read}, {"compare_seconds", c}, {"tpdm", r.tpdm}});
    }
    // The cone against a copy with noise in random directions: Hausdorff and
    // RMS search the fan of slivers for each sample, on oriented boxes
    // (SurfaceIndex: on axis-aligned ones, 50 s at 50,000 triangles).
    {
      const Mesh m = parse_mesh(cone, MeshFormat::off, "hub.off");
      NoiseOptions noise;
      noise.direction = NoiseDirection::random;
      const Mesh moved = add_noise(m, noise);
      SurfaceDistance d;
      const double s = timed([&] { d = surface_distance(m, moved); });
      const bool oriented = SurfaceIndex(m).oriented();
      std::printf("cone against a noisy copy: Hausdorff and RMS (%d samples per face) %.3f s, %s boxes\n",
                  SamplingOptions{}.samples_per_face, s, oriented ? "oriented" : "axis-aligned");
      report["hub_cone_distances"] = {{"seconds", s}, {"hausdorff", d.hausdorff}, {"rms", d.rms},
                                      {"oriented_boxes", oriented}};
    }
    report["hubs"] = rows;
  }

  // 7. MSDM2 and FMPD (issue 16) of a noisy pair, in memory: FMPD, MSDM2 in
  // MEPP2's direction alone, both directions (what compare --metrics msdm2
  // computes), and the five metrics together; MSDM2 also with the noise of
  // section 1's files (0.0002 of the diagonal).
  if (other_metrics) {
    const Mesh ref = bench::bumpy_torus_of_size(metrics_size);
    NoiseOptions noise;
    noise.amplitude = 0.001;
    const Mesh dist = add_noise(ref, noise);
    FmpdResult f;
    const double fmpd_s = timed([&] { f = fmpd(ref, dist); });
    Msdm2Direction one;
    const double one_s = timed([&] { one = msdm2_direction(dist, ref); });
    Msdm2Result both;
    const double both_s = timed([&] { both = msdm2(ref, dist); });
    const Mesh light = with_noise(ref);
    const double light_one_s = timed([&] { msdm2_direction(light, ref); });
    const double light_both_s = timed([&] { msdm2(ref, light); });
    // The five metrics of compare --metrics tpdm,msdm2,fmpd,hausdorff,rms
    // (compare_pair: they share the meshes' connectivity and indices), and
    // the same five one call each (each builds its own).
    PairOptions all;
    all.metrics = {MetricKind::tpdm, MetricKind::msdm2, MetricKind::fmpd, MetricKind::hausdorff, MetricKind::rms};
    const double together_s = timed([&] { compare_pair(ref, dist, all); });
    const double alone_s = timed([&] {
      compare(ref, dist, all.compare);
      surface_distance(ref, dist, all.sampling);
      msdm2(ref, dist, all.msdm2);
      fmpd(ref, dist, all.fmpd);
    });
    std::printf("\nother metrics, %zu-vertex noisy pair in memory: FMPD %.4f (unclamped %.4f) in %.2f s; MSDM2 %.4f in %.2f s "
                "(MEPP2's direction), both directions %.2f s; all five metrics %.2f s together (shared structures), "
                "%.2f s one call each\n",
                ref.points.size(), f.fmpd, f.unclamped, fmpd_s, one.msdm2, one_s, both_s, together_s, alone_s);
    std::printf("MSDM2 with the noise of section 1's files (0.0002 of the diagonal): %.2f s (MEPP2's direction), "
                "both directions %.2f s\n", light_one_s, light_both_s);
    report["other_metrics"] = {{"vertices", ref.points.size()}, {"fmpd", f.fmpd}, {"fmpd_unclamped", f.unclamped},
                               {"fmpd_seconds", fmpd_s},
                               {"msdm2", one.msdm2}, {"msdm2_one_direction_seconds", one_s},
                               {"msdm2_both_directions_seconds", both_s}, {"all_metrics_together_seconds", together_s},
                               {"all_metrics_one_call_each_seconds", alone_s},
                               {"msdm2_files_noise_one_direction_seconds", light_one_s},
                               {"msdm2_files_noise_both_directions_seconds", light_both_s}};
  }


  // 8. Hausdorff and RMS (issue 17): 10 samples per face, both sides, against
  // TPDM's compare of the same pair (in memory, alternately, the fastest of
  // `repeats`), and their speed-up from 1 thread.
  if (distances) {
    std::printf("\nHausdorff and RMS, 10 samples per face both sides, against TPDM (fastest of %d, alternately)\n"
                "%10s %10s %10s %8s %12s %10s %9s\n",
                repeats, "vertices", "tpdm_s", "hd_rms_s", "ratio", "1_thread_s", "speed-up", "same");
    json rows = json::array();
    for (std::size_t n : parse_sizes(distance_arg)) {
      const Mesh ref = bench::bumpy_torus_of_size(n), dist = with_noise(ref);
      double t = std::numeric_limits<double>::infinity(), d = t, one = t;
      SurfaceDistance sd, sd1;
      for (int k = 0; k < repeats; ++k) {
        t = std::min(t, timed([&] { compare(ref, dist); }));
        d = std::min(d, timed([&] { sd = surface_distance(ref, dist); }));
      }
      set_thread_count(1);
      one = timed([&] { sd1 = surface_distance(ref, dist); });
      set_thread_count(threads);
      const bool same = sd.rms == sd1.rms && sd.hausdorff == sd1.hausdorff;
      std::printf("%10zu %10.3f %10.3f %8.2f %12.3f %9.2fx %9s\n", ref.points.size(), t, d, d / t, one, one / d,
                  same ? "bitwise" : "DIFFERS");
      rows.push_back({{"vertices", ref.points.size()}, {"tpdm_seconds", t}, {"distances_seconds", d},
                      {"ratio", d / t}, {"one_thread_seconds", one}, {"speed_up", one / d}, {"identical", same},
                      {"samples_each_way", sd.ab.samples}, {"hausdorff", sd.hausdorff}, {"rms", sd.rms}});
    }
    report["distances"] = rows;
    // Surfaces far apart (a pair not aligned: the copy moved by 100
    // diagonals): every triangle lies within each sample's first bound.
    const Mesh ref = bench::bumpy_torus_of_size(50000);
    Mesh far = with_noise(ref);
    const double shift = 100 * bounding_box(ref).diagonal();
    for (Vec3& p : far.points) p.x() += shift;
    SurfaceDistance sd;
    const double s = timed([&] { sd = surface_distance(ref, far); });
    std::printf("%zu vertices against a copy 100 diagonals away: %.3f s\n", ref.points.size(), s);
    report["distances_far_apart"] = {{"vertices", ref.points.size()}, {"seconds", s}, {"hausdorff", sd.hausdorff}};
    // A registration off by 0.003 and 0.03 of the diagonal (one to two, then
    // 15 edges): each sample's own triangle is that far, the surface nearer.
    json moved = json::array();
    for (double by : {0.003, 0.03}) {
      Mesh copy = ref;
      for (Vec3& p : copy.points) p.y() += by * bounding_box(ref).diagonal();
      const double t = timed([&] { sd = surface_distance(ref, copy); });
      std::printf("%zu vertices against a copy moved by %g of the diagonal: %.3f s\n", ref.points.size(), by, t);
      moved.push_back({{"moved_by", by}, {"seconds", t}, {"hausdorff", sd.hausdorff}});
    }
    report["distances_moved"] = moved;
  }

  // 9. Many pairs (issue 17): a pair's cost with the reference prepared once
  // (PreparedReference, as eval and batch do) against a one-off compare; and
  // the command's start-up on a 10k pair (the restart for huge pages).
  if (many_pairs) {
    std::printf("\nper pair, prepared reference against one-off compare (fastest of %d)\n%10s %12s %12s %12s %8s\n",
                repeats, "vertices", "prepare_s", "per_pair_s", "one_off_s", "saved");
    json rows = json::array();
    for (std::size_t n : parse_sizes(prepared_arg)) {
      const Mesh ref = bench::bumpy_torus_of_size(n), dist = with_noise(ref);
      double prep = std::numeric_limits<double>::infinity(), pair = prep, once = prep;
      for (int k = 0; k < repeats; ++k) {
        std::unique_ptr<PreparedReference> p;
        prep = std::min(prep, timed([&] { p = std::make_unique<PreparedReference>(ref); }));
        pair = std::min(pair, timed([&] { compare(*p, dist); }));
        once = std::min(once, timed([&] { compare(ref, dist); }));
      }
      std::printf("%10zu %12.3f %12.3f %12.3f %7.0f%%\n", ref.points.size(), prep, pair, once,
                  100 * (1 - pair / once));
      rows.push_back({{"vertices", ref.points.size()}, {"prepare_seconds", prep}, {"per_pair_seconds", pair},
                      {"one_off_seconds", once}});
    }
    report["prepared"] = rows;
    // Start-up: `tpdm compare` on a 10k pair as a process, with and without
    // the restart, against the comparison itself.
    const std::string tpdm = (std::filesystem::canonical("/proc/self/exe").parent_path().parent_path() / "tpdm").string();
    if (std::filesystem::exists(tpdm)) {
      const Mesh ref = bench::bumpy_torus_of_size(10000);
      const std::string a = dir + "/small_ref.ply", b = dir + "/small_dist.ply";
      write_mesh(ref, a);
      write_mesh(with_noise(ref), b);
      auto run = [&](const std::string& command) {
        double best = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 5; ++k) best = std::min(best, timed([&] { (void)!std::system(command.c_str()); }));
        return best;
      };
      const std::string args = " compare " + a + " " + b + " > /dev/null 2>&1";
      const double with_restart = run(tpdm + args), without = run("TPDM_NO_HUGE_PAGES=1 " + tpdm + args);
      const double version = run(tpdm + " --version > /dev/null 2>&1");
      double inside = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 5; ++k)
        inside = std::min(inside, timed([&] { compare(read_mesh(a), read_mesh(b)); }));
      std::printf("\nstart-up, 10k pair (fastest of 5): `tpdm compare` %.3f s (without the restart %.3f s), "
                  "`tpdm --version` %.3f s, the reading and comparison alone %.3f s\n",
                  with_restart, without, version, inside);
      report["start_up"] = {{"compare_seconds", with_restart}, {"compare_without_restart_seconds", without},
                            {"version_seconds", version}, {"in_process_seconds", inside}};
    }
  }

  // 10. The largest pair (issue 17): end to end in a child process at the
  // 1M pair's ball population, against the 1M pair: time per vertex, peak memory.
  if (largest) {
    std::printf("\nlargest pair, end to end from PLY files, ball population of the 1M pair\n%10s %8s %10s %10s %12s %9s\n",
                "vertices", "ball", "ratio", "total_s", "us/vertex", "peak_MB");
    json rows = json::array();
    double ratio_1m = 0;
    for (std::size_t n : {std::size_t{1000000}, largest_size}) {
      double ratio = 0.005;
      std::size_t nv = 0;
      {
        const Mesh ref = bench::bumpy_torus_of_size(n);
        write_mesh(ref, dir + "/large_ref.ply");
        write_mesh(with_noise(ref), dir + "/large_dist.ply");
        nv = ref.points.size();
        // The same radius in vertices: the ratio shrinks as 1 / sqrt(n).
        ratio = ratio_1m > 0 ? ratio_1m * std::sqrt(1e6 / static_cast<double>(nv)) : 0.005;
      }
      if (ratio_1m == 0) ratio_1m = 0.005;
      const json j = in_child(dir + "/large_ref.ply", dir + "/large_dist.ply", dir + "/large_map.ply", ratio);
      if (j.contains("error")) {
        std::printf("%10zu error: %s\n", nv, j["error"].get<std::string>().c_str());
        continue;
      }
      const double total = j["end_to_end"];
      std::printf("%10zu %8.1f %10.5f %10.3f %12.3f %9.0f\n", nv, j["mean_ball_vertices"].get<double>(), ratio, total,
                  1e6 * total / static_cast<double>(nv), j["peak_memory_mb"].get<double>());
      rows.push_back({{"vertices", nv}, {"radius_ratio", ratio}, {"result", j}});
    }
    std::filesystem::remove(dir + "/large_ref.ply");
    std::filesystem::remove(dir + "/large_dist.ply");
    std::filesystem::remove(dir + "/large_map.ply");
    report["largest"] = rows;
  }

  // 11. The speed targets of the issues that this run measured: met, or
  // missed by how much and why (docs/performance.md has each one's history).
  {
    struct Target {
      std::string what;
      double measured, limit;
      bool at_least;    // a lower limit (a speed-up) instead of an upper one
      const char* why;  // where it is missed
    };
    const char* noisy = "met in docs/performance.md's interleaved runs; it varies with the machine's load";
    const char* walk = "eq. 1's frontier (crossing edges, cut triangles) and the per-mesh work take >= 0.93 s of each "
                       "field even with a free walk; a patch-local walk measured 1.4x slower (twelfth session); the distorted "
                       "balls from the reference's walk saved at most 3 % (nineteenth; docs/performance.md)";
    const char* msdm2 = "MEPP2's neighbourhoods (up to 0.02 of the box) hold ~700 vertices at 1M; this pair's noise "
                        "(0.001 of the diagonal, half an edge) makes their walk about 1.25x dearer than with the files' "
                        "noise (0.0002, two lines below)";
    const char* msdm2_files = "MEPP2's neighbourhoods (up to 0.02 of the box) hold ~720 vertices at 1M, and their walk, "
                              "at 1.6 ns per edge examined, is most of the time (docs/performance.md)";
    const char* msdm2_both = "both directions walk the neighbourhoods (~720 vertices each at 1M) of both meshes, "
                             "twice one direction's work; one walk serving both sides measured 1.17x slower (fifteenth "
                             "session), and neighbourhoods from a grid checked by support 2.3x slower than the walk "
                             "(twenty-third; docs/performance.md)";
    std::vector<Target> targets;
    auto near_1m = [](const json& j) {
      const double v = j.value("vertices", 0.0);
      return v > 0.9e6 && v < 1.1e6;
    };
    for (const json& size : report["sizes"]) {
      const json& j = size["noise"];
      if (!j.contains("compare") || !near_1m(j)) continue;
      const double from_files = j["read"].get<double>() + j["compare"].get<double>();
      targets.push_back({"[4] TPDM 1M pair, read + compare (s)", from_files, 4.0, false, noisy});
      targets.push_back({"[17.2] the same, with a cheaper walk (s)", from_files, 2.5, false, walk});
      targets.push_back({"[4] curvature of the 1M reference (s)", j["stages"]["curvature_reference"], 1.5, false,
                         noisy});
      targets.push_back({"[4] matching of 1M (s)", j["stages"]["matching"], 0.8, false, noisy});
      targets.push_back({"[4] peak memory of the 1M pair (MB)", j["peak_memory_mb"], 1536, false, noisy});
    }
    if (report.contains("distances"))
      for (const json& r : report["distances"])
        if (near_1m(r)) {
          targets.push_back({"[17.1] Hausdorff+RMS / TPDM compare, 1M", r["ratio"], 1.5, false, noisy});
          targets.push_back({"[17.1] Hausdorff+RMS speed-up, 2 threads", r["speed_up"], 1.7, true, noisy});
        }
    if (report.contains("largest") && report["largest"].size() == 2) {
      const json &a = report["largest"][0], &b = report["largest"][1];
      const double per_a = a["result"]["end_to_end"].get<double>() / a["vertices"].get<double>();
      const double per_b = b["result"]["end_to_end"].get<double>() / b["vertices"].get<double>();
      targets.push_back({"[17.3] largest pair's time per vertex / 1M's", per_b / per_a, 1.3, false, noisy});
      targets.push_back({"[17.3] largest pair's peak memory (MB)", b["result"]["peak_memory_mb"], 6144, false, noisy});
    }
    if (report.contains("other_metrics") && near_1m(report["other_metrics"])) {
      const json& m = report["other_metrics"];
      targets.push_back({"[16] FMPD, 1M in memory (s)", m["fmpd_seconds"], 2.0, false, noisy});
      targets.push_back({"[16] MSDM2 one direction, 1M in memory (s)", m["msdm2_one_direction_seconds"], 10.0, false,
                         msdm2});
      targets.push_back({"[16] MSDM2 both directions, 1M in memory (s)", m["msdm2_both_directions_seconds"], 10.0,
                         false, msdm2_both});
      targets.push_back({"[16] MSDM2 one direction, files' noise (s)", m["msdm2_files_noise_one_direction_seconds"],
                         10.0, false, msdm2_files});
      targets.push_back({"[16] MSDM2 both directions, files' noise (s)", m["msdm2_files_noise_both_directions_seconds"],
                         10.0, false, msdm2_both});
    }
    if (!targets.empty())
      std::printf("\ntargets measured in this run ([issue.item])\n%-46s %9s %9s\n", "", "measured", "limit");
    json rows = json::array();
    for (const Target& t : targets) {
      const bool met = t.at_least ? t.measured >= t.limit : t.measured <= t.limit;
      char verdict[64] = "met";
      const double by = t.at_least ? t.limit / t.measured : t.measured / t.limit;
      if (!met) std::snprintf(verdict, sizeof verdict, "missed by %.2fx: ", by);
      std::printf("%-46s %9.3f %9.3f  %s%s\n", t.what.c_str(), t.measured, t.limit, verdict, met ? "" : t.why);
      rows.push_back({{"target", t.what}, {"measured", t.measured}, {"limit", t.limit}, {"met", met},
                      {"why", met ? "" : t.why}});
    }
    report["targets"] = rows;
  }

  if (!json_path.empty()) {
    std::FILE* f = std::fopen(json_path.c_str(), "w");
    if (f) {
      std::fputs(report.dump(2).c_str(), f);
      std::fclose(f);
    }
  }
  return 0;
}
