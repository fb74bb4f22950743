// Permissible-speed maps (map.hpp): IK along the grid's lines, m_u and ISO's speed at every
// reachable point, the lines spread over worker threads.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/request.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/data/csv.hpp"
#include "hrimpact/robot/map.hpp"

namespace hrimpact {

std::size_t MapGrid::size() const {
  return static_cast<std::size_t>(steps[0]) * static_cast<std::size_t>(steps[1]) *
         static_cast<std::size_t>(steps[2]);
}

Vec3 MapGrid::Point(std::size_t index) const {
  const std::size_t nx = steps[0], ny = steps[1];
  const std::size_t ijk[3] = {index % nx, (index / nx) % ny, index / (nx * ny)};
  Vec3 p{};
  for (int a = 0; a < 3; ++a)
    p[a] = steps[a] == 1 ? lower[a]
                         : lower[a] + (upper[a] - lower[a]) * static_cast<double>(ijk[a]) /
                                          static_cast<double>(steps[a] - 1);
  return p;
}

void MapGrid::Validate() const {
  for (int a = 0; a < 3; ++a) {
    const char axis = "xyz"[a];
    if (!std::isfinite(lower[a]) || !std::isfinite(upper[a]))
      throw InputError(fmt::format("grid: the {} bounds must be finite", axis));
    if (steps[a] < 1 || steps[a] > 1000)
      throw InputError(
          fmt::format("grid: {} steps must be within 1 to 1000 (got {})", axis, steps[a]));
    if (steps[a] == 1 && lower[a] != upper[a])
      throw InputError(
          fmt::format("grid: one {} step needs equal {} bounds (a plane; got {} and {})", axis,
                      axis, lower[a], upper[a]));
    if (steps[a] > 1 && !(lower[a] < upper[a]))
      throw InputError(fmt::format("grid: the {} bounds must increase (got {} to {})", axis,
                                   lower[a], upper[a]));
  }
  if (size() > 1000000)
    throw InputError(fmt::format("grid: {} points is too many (at most 1e6)", size()));
}

namespace {

// Everything one worker needs: its own solvers.
struct Worker {
  RobotContact contact;
};

struct MapJob {
  const RobotModel& robot;
  const IsoData& iso;
  const BodyRegion& region;
  const RobotMapOptions& o;
  Vec3 u;
  RobotMap& map;
};

// The model's largest passing contact speed with the robot's effective mass m_u: the limit
// search as `hrimpact limit` runs it with that robot mass. When the search's whole range
// passes, LimitResult::speed is the range's upper end and bound "range" says so.
LimitResult ModelLimit(const MapModel& m, const IsoData& iso, const AssessOptions& o, SimData& ws,
                       RobotMapPoint& p) {
  Scenario sc = m.scenario;
  sc.robot = WithRobotBody(m.scenario.robot, p.effective_mass, m.scenario.robot.drive_force);
  const LimitResult lr = sc.robot.kind == MotionKind::kReactive
                             ? LimitSpeed(m.params, sc, iso, o, m.limit, m.sim, ws)
                             : LimitDepth(m.params, sc, iso, o, m.limit, m.sim, ws);
  p.model_status = lr.status;
  p.model_bound = lr.status == SimStatus::kOk ? lr.bound : std::string(SimStatusName(lr.status));
  if (lr.status == SimStatus::kOk && lr.speed) p.model_speed = lr.speed;
  return lr;
}

// Runs body(i) for i in [0, n) on `threads` threads, each with its own state from make();
// the first exception stops the others and is rethrown here.
template <class Make, class Body>
void ParallelFor(std::size_t n, int threads, Make make, Body body) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&] {
    try {
      auto state = make();
      for (std::size_t i = next++; i < n; i = next++) body(state, i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads && static_cast<std::size_t>(t) < n; ++t) pool.emplace_back(run);
  run();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// One point: reach it from `from` (then from the seed), then its masses and speeds.
// Returns the configuration to continue the line from (empty: start again from the seed).
std::vector<double> DoPoint(const MapJob& job, Worker& w, std::size_t index,
                            const std::vector<double>& from) {
  RobotMapPoint& p = job.map.points[index];
  p.target = job.o.grid.Point(index);
  ReachResult r;
  if (!from.empty()) r = w.contact.Reach(p.target, from, job.o.keep_orientation, 1e-7);
  if (!r.reached) r = w.contact.Reach(p.target, job.o.seed, job.o.keep_orientation, 1e-7);
  if (!r.reached) {
    p.reason = r.reason;
    return {};
  }
  const EffectiveMass m = w.contact.Mass(r.q, job.u);
  if (!m.singular.empty()) {
    p.reason = m.singular;
    return r.q;
  }
  p.reachable = true;
  p.q = r.q;
  p.effective_mass = m.effective_mass;
  p.iso_speed = IsoSpeedForMass(job.region, job.o.iso.site, ContactType::kTransient,
                                m.effective_mass, job.o.iso.area)
                    .speed;
  return r.q;
}

}  // namespace

RobotMap BuildRobotMap(const RobotModel& robot, const ContactPoint& contact, const IsoData& iso,
                       const RobotMapOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  o.grid.Validate();
  const Vec3 u = UnitDirection(o.direction);
  CheckJointPositions(o.seed, robot);
  if (o.threads < 1 || o.threads > 1024)
    throw InputError(fmt::format("threads: must be within 1 to 1024 (got {})", o.threads));
  // ISO's speeds hold for every body region.
  AssessOptions resolve = o.iso;
  if (resolve.region.empty()) resolve.region = kModelRegion;
  // ISO's speed holds for any region; the impact models are of a lower arm.
  if (!o.model) resolve.allow_other_region = true;
  const BodyRegion& region = ResolveRegion(iso, resolve);
  RobotMap map;
  map.robot = robot.name();
  map.tip = contact.link;
  map.grid = o.grid;
  map.direction = u;
  for (const auto& j : robot.joints()) map.joints.push_back(j.name);
  map.points.resize(o.grid.size());
  {
    RobotContact c(robot, contact);  // the contact's checks, before any thread starts
    const EffectiveMass m0 = c.Mass(o.seed, u);
    map.iso_mass = m0.iso_mass;
    // The motion as a robot body (a finite mass; the seed's m_u, or 1 kg where it is
    // unbounded): a motion that cannot be one (retract) or a bad drive_force fails here.
    if (o.model)
      (void)WithRobotBody(o.model->scenario.robot, m0.singular.empty() ? m0.effective_mass : 1.0,
                          o.model->scenario.robot.drive_force);
  }
  const PermissibleSpeed v_iso =
      IsoSpeedForMass(region, o.iso.site, ContactType::kTransient, map.iso_mass, o.iso.area);
  map.iso_speed = v_iso.speed;
  map.region = region.id;
  map.site = v_iso.site;
  if (o.model) {
    map.model = std::string(ModelName(o.model->params.kind()));
    map.model_motion = std::string(MotionKindName(o.model->scenario.robot.kind));
  }
  const MapJob job{robot, iso, region, o, u, map};

  // The grid's first column, one after the other (each from the one before), then every
  // line along x from its first point: the same configurations for any thread count.
  const std::size_t nx = o.grid.steps[0], lines = o.grid.size() / nx;
  std::vector<std::vector<double>> starts(lines);
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  auto report = [&](std::size_t n) {
    const std::size_t now = done += n;
    if (!o.progress) return;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    o.progress(now, map.points.size());
  };
  // With a model, the geometry is quick beside the limit searches: progress counts those.
  const bool model = o.model.has_value();
  {
    Worker w{RobotContact(robot, contact)};
    std::vector<double> from = o.seed;
    for (std::size_t l = 0; l < lines; ++l) {
      std::vector<double> got = DoPoint(job, w, l * nx, from);
      if (!got.empty()) from = got;
      starts[l] = std::move(got);
      if (!model) report(1);
    }
  }
  ParallelFor(
      lines, o.threads, [&] { return Worker{RobotContact(robot, contact)}; },
      [&](Worker& w, std::size_t l) {
        std::vector<double> from = starts[l];
        for (std::size_t i = 1; i < nx; ++i) from = DoPoint(job, w, l * nx + i, from);
        if (!model) report(nx - 1);
      });
  for (const auto& p : map.points) map.reachable += p.reachable;
  if (model) {
    // Every reachable point is its own work unit: the searches' costs differ from point to
    // point, and each depends on m_u alone, so the answer does not depend on the threads.
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < map.points.size(); ++i)
      if (map.points[i].reachable) todo.push_back(i);
    report(map.points.size() - todo.size());
    LimitResult first;  // the search's range, the same at every point
    ParallelFor(
        todo.size(), o.threads, [] { return SimData(); },
        [&](SimData& ws, std::size_t k) {
          LimitResult lr = ModelLimit(*o.model, iso, resolve, ws, map.points[todo[k]]);
          if (k == 0) first = std::move(lr);
          report(1);
        });
    map.model_min_speed = first.min_speed;
    map.model_max_speed = first.max_speed;
    map.model_extrapolated = first.extrapolated;
  }
  map.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return map;
}

std::string RobotMapCsv(const RobotMap& map) {
  const Vec3& u = map.direction;
  std::string out = fmt::format(
      "# robot map: robot={} tip={} direction={},{},{} region={} site={} "
      "iso_mass={} iso_speed={}",
      map.robot, map.tip, u[0], u[1], u[2], map.region, map.site, map.iso_mass, map.iso_speed);
  const bool model = !map.model.empty();
  if (model)
    out +=
        fmt::format(" model={} motion={} search={}:{} extrapolated={}", map.model, map.model_motion,
                    map.model_min_speed, map.model_max_speed, map.model_extrapolated ? 1 : 0);
  out += "\n";
  out += "x,y,z,reachable,effective_mass,iso_speed";
  if (model) out += ",model_speed,model_bound";
  for (const auto& j : map.joints) out += "," + j;
  out += "\n";
  for (const auto& p : map.points) {
    out += fmt::format("{:.9g},{:.9g},{:.9g},{:d}", p.target[0], p.target[1], p.target[2],
                       p.reachable);
    if (p.reachable) {
      out += fmt::format(",{:.9g},{:.9g}", p.effective_mass, p.iso_speed);
      if (model)
        out += fmt::format(",{},{}", p.model_speed ? fmt::format("{:.9g}", *p.model_speed) : "",
                           p.model_bound);
      for (double q : p.q) out += fmt::format(",{:.12g}", q);
    } else {
      out += model ? ",,,," : ",,";
      for (std::size_t j = 0; j < map.joints.size(); ++j) out += ",";
    }
    out += "\n";
  }
  return out;
}

}  // namespace hrimpact

namespace hrimpact {

namespace {

// The grid whose points the rows are, in order: each axis' distinct values.
MapGrid GridOfRows(const CsvTable& t, std::string_view source) {
  MapGrid g;
  const char* names[] = {"x", "y", "z"};
  std::vector<double> axis[3];
  for (int a = 0; a < 3; ++a) {
    axis[a] = t.Column(names[a]);
    std::sort(axis[a].begin(), axis[a].end());
    axis[a].erase(std::unique(axis[a].begin(), axis[a].end()), axis[a].end());
    g.lower[a] = axis[a].front();
    g.upper[a] = axis[a].back();
    g.steps[a] = static_cast<int>(axis[a].size());
  }
  if (g.size() != t.rows())
    throw InputError(fmt::format("{}: {} rows are not the {} x {} x {} grid of their x, y, z",
                                 source, t.rows(), g.steps[0], g.steps[1], g.steps[2]));
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const Vec3 p = g.Point(r);
    for (int a = 0; a < 3; ++a)
      if (std::abs(t.columns[t.Find(names[a])][r] - p[a]) > 1e-6 * (1 + std::abs(p[a])))
        throw InputError(fmt::format("{}:{}: the rows are not in the grid's order (x fastest)",
                                     source, t.row_line[r]));
  }
  return g;
}

}  // namespace

RobotMap ParseRobotMapCsv(std::string_view text, std::string_view source) {
  constexpr std::string_view kHead = "# robot map: ";
  if (!text.starts_with(kHead))
    throw InputError(
        fmt::format("{}:1: not a robot map (expected a first line \"{}...\")", source, kHead));
  const std::string_view line = text.substr(kHead.size(), text.find('\n') - kHead.size());
  std::map<std::string, std::string, std::less<>> keys;
  for (std::size_t p = 0; p < line.size();) {
    const std::size_t end = std::min(line.find(' ', p), line.size());
    const std::string_view kv = line.substr(p, end - p);
    const std::size_t eq = kv.find('=');
    if (eq != std::string_view::npos) keys[std::string(kv.substr(0, eq))] = kv.substr(eq + 1);
    p = end + 1;
  }
  auto key = [&](std::string_view k) -> const std::string& {
    const auto it = keys.find(k);
    if (it == keys.end())
      throw InputError(fmt::format("{}:1: the first line has no {}=", source, k));
    return it->second;
  };
  auto number = [&](std::string_view k) {
    return ParseNumber(key(k), fmt::format("{}:1: {}", source, k));
  };
  RobotMap map;
  map.robot = key("robot");
  map.tip = key("tip");
  map.region = key("region");
  map.site = key("site");
  map.iso_mass = number("iso_mass");
  map.iso_speed = number("iso_speed");
  const CsvTable t = ParseCsv(text, source);
  const std::string& dir = key("direction");
  for (int a = 0, p = 0; a < 3; ++a) {
    const std::size_t comma = a < 2 ? dir.find(',', p) : dir.size();
    if (comma == std::string::npos)
      throw InputError(fmt::format("{}:1: direction= needs three numbers", source));
    map.direction[a] =
        ParseNumber(dir.substr(p, comma - p), fmt::format("{}:1: direction", source));
    p = static_cast<int>(comma) + 1;
  }
  map.grid = GridOfRows(t, source);
  const int reach = t.Find("reachable"), mu = t.Find("effective_mass"), v = t.Find("iso_speed");
  if (reach < 0 || mu < 0 || v < 0)
    throw InputError(fmt::format(
        "{}: a robot map has the columns reachable, effective_mass and iso_speed", source));
  const bool model = keys.count("model") > 0;
  if (model) {
    map.model = key("model");
    map.model_motion = key("motion");
    const std::string& range = key("search");
    const std::size_t colon = range.find(':');
    if (colon == std::string::npos)
      throw InputError(fmt::format("{}:1: search= needs LO:HI (got '{}')", source, range));
    map.model_min_speed = ParseNumber(range.substr(0, colon), fmt::format("{}:1: search", source));
    map.model_max_speed = ParseNumber(range.substr(colon + 1), fmt::format("{}:1: search", source));
    map.model_extrapolated = key("extrapolated") == "1";
  }
  const int ms = t.Find("model_speed");
  if (model && (ms != v + 1 || t.Find("model_bound") != ms + 1))
    throw InputError(
        fmt::format("{}: a map with model= has the columns model_speed and "
                    "model_bound after iso_speed",
                    source));
  // model_bound is a word: the CSV table holds numbers, so it is cut from the row's line.
  std::vector<std::string_view> lines;
  if (model)
    for (std::size_t p = 0; p <= text.size();) {
      const std::size_t nl = std::min(text.find('\n', p), text.size());
      lines.push_back(text.substr(p, nl - p));
      p = nl + 1;
    }
  auto bound_of = [&](std::size_t r) {
    std::string_view line = lines.at(static_cast<std::size_t>(t.row_line[r]) - 1);
    for (int c = 0; c <= ms && !line.empty(); ++c)
      line.remove_prefix(std::min(line.find(','), line.size() - 1) + 1);
    std::string b(line.substr(0, line.find(',')));
    while (!b.empty() && (b.back() == '\r' || b.back() == ' ')) b.pop_back();
    return b;
  };
  const std::size_t first_joint = static_cast<std::size_t>(ms >= 0 ? ms + 2 : v + 1);
  for (std::size_t c = first_joint; c < t.header.size(); ++c) map.joints.push_back(t.header[c]);
  map.points.resize(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    RobotMapPoint& p = map.points[r];
    p.target = map.grid.Point(r);
    p.reachable = t.columns[reach][r] == 1;
    if (!p.reachable) continue;
    p.effective_mass = t.columns[mu][r];
    p.iso_speed = t.columns[v][r];
    if (model) {
      if (std::isfinite(t.columns[ms][r])) p.model_speed = t.columns[ms][r];
      p.model_bound = bound_of(r);
    }
    if (!std::isfinite(p.effective_mass) || !std::isfinite(p.iso_speed))
      throw InputError(
          fmt::format("{}:{}: a reachable point needs its effective_mass and "
                      "iso_speed",
                      source, t.row_line[r]));
    for (std::size_t c = first_joint; c < t.header.size(); ++c) p.q.push_back(t.columns[c][r]);
    ++map.reachable;
  }
  return map;
}

}  // namespace hrimpact
