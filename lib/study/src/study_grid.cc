// The study's grid jobs (sweep, basin, orbit_diagram): options from the study, checkpoint and
// resume, the split over processes, and the result files.
#include "hybridgait/study/study_grid.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/jobs/model_inputs.h"
#include "hybridgait/pictures/scan_pictures.h"
#include "hybridgait/results/scan_output.h"

namespace hybridgait {
namespace {

// ------------------------------------------------------------------ options from the study

// The job's grid description; a grid job has one (the reader's).
const GridJob& Grid(const StudyJob& job) {
  const GridJob* g = job.grid();
  if (g == nullptr) throw InvalidArgument(job.where + ": not a grid job");
  return *g;
}

// The scan layer's options from the job's description, every value set checked against the
// option schema (named at its place in the study file).
SweepOptions MakeSweep(const StudyJob& job, const SimulatorOptions& sim, int threads) {
  const GridJob& g = Grid(job);
  SweepOptions o;
  for (const GridJob::Axis& a : g.axes) o.axes.push_back({a.name, a.values});
  o.max_points = g.max_points;
  o.cycle.stride_map.simulator = sim;
  if (g.floquet) o.cycle.floquet.method = *g.floquet;
  o.cycle.max_iterations = static_cast<int>(
      OptionValue(option::kMaxIterations, g.max_iterations, o.cycle.max_iterations, g.places));
  o.cycle.residual_tolerance = OptionValue(option::kResidualTolerance, g.residual_tolerance,
                                           o.cycle.residual_tolerance, g.places);
  o.threads = threads;
  return o;
}

BasinOptions MakeBasin(const StudyJob& job, const GridJobInputs& in, const SimulatorOptions& sim,
                       int threads) {
  const GridJob& g = Grid(job);
  BasinOptions o;
  o.x_state = g.axes.at(0).name;
  o.y_state = g.axes.at(1).name;
  const double cx = g.relative ? in.y0[in.model->continuous_states().IndexOf(o.x_state)] : 0;
  const double cy = g.relative ? in.y0[in.model->continuous_states().IndexOf(o.y_state)] : 0;
  o.x_lo = cx + g.axes[0].from;
  o.x_hi = cx + g.axes[0].to;
  o.y_lo = cy + g.axes[1].from;
  o.y_hi = cy + g.axes[1].to;
  o.nx = g.axes[0].n;
  o.ny = g.axes[1].n;
  o.max_points = g.max_points;
  o.max_strides = static_cast<int>(
      OptionValue(option::kBasinMaxStrides, g.max_strides, o.max_strides, g.places));
  o.tolerance = OptionValue(option::kScanTolerance, g.tolerance, o.tolerance, g.places);
  o.max_period = static_cast<int>(OptionValue(option::kMaxPeriod, g.max_period, o.max_period, g.places));
  o.map.simulator = sim;
  o.threads = threads;
  return o;
}

OrbitDiagramOptions MakeOrbit(const StudyJob& job, const SimulatorOptions& sim, int threads) {
  const GridJob& g = Grid(job);
  OrbitDiagramOptions o;
  o.parameter = g.axes.at(0).name;
  o.values = g.axes[0].values;
  o.max_points = g.max_points;
  o.transient_strides = static_cast<int>(
      OptionValue(option::kTransientStrides, g.transient_strides, o.transient_strides, g.places));
  o.recorded_strides = static_cast<int>(
      OptionValue(option::kRecordedStrides, g.recorded_strides, o.recorded_strides, g.places));
  o.tolerance = OptionValue(option::kScanTolerance, g.tolerance, o.tolerance, g.places);
  o.max_period = static_cast<int>(OptionValue(option::kMaxPeriod, g.max_period, o.max_period, g.places));
  o.follow = g.follow;
  o.map.simulator = sim;
  o.threads = threads;
  return o;
}

// ------------------------------------------------------------------ checkpoint

[[noreturn]] void DamagedCheckpoint(const std::string& path, const std::string& what) {
  throw InvalidArgument("the checkpoint '" + path + "' " + what +
                        "; delete it and run the study afresh, not resumed");
}

// The checkpoint at `path` as text (*all) and its records: false if there is none (or it is
// empty). Only a
// regular file is read (a FIFO would block, a device never end); every complete line after the
// header must be a JSON object with an integer "index".
bool ReadCheckpoint(const std::string& path, std::string* all, std::vector<Json>* records) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st)) return false;
  if (!std::filesystem::is_regular_file(st)) DamagedCheckpoint(path, "is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) DamagedCheckpoint(path, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  *all = text.str();
  if (all->empty()) return false;  // killed before its header was written: no point is done
  size_t pos = all->find('\n');
  if (pos == std::string::npos) DamagedCheckpoint(path, "has no header line");
  for (size_t next; (next = all->find('\n', pos + 1)) != std::string::npos; pos = next) {
    Json record;
    try {
      record = Json::parse(all->substr(pos + 1, next - pos - 1));
    } catch (const Json::exception&) {
      DamagedCheckpoint(path, "has a damaged line");
    }
    if (!record.is_object() || !record.contains("index") || !record["index"].is_number_integer()) {
      DamagedCheckpoint(path, "has a record without its point's index");
    }
    records->push_back(std::move(record));
  }
  return true;
}

// DIR/NAME.checkpoint: a header line that identifies the job's inputs, then one JSON record per
// finished point, appended as it finishes (one write(2) of a whole line). A line cut short by a
// kill (no newline) is ignored on resume, so the file is always a valid prefix.
class Checkpoint {
 public:
  Checkpoint(const std::string& path, const std::string& header, bool resume,
             std::vector<Json>* records)
      : path_(path) {
    std::string all;
    if (resume && ReadCheckpoint(path, &all, records)) {
      Require(all.substr(0, all.find('\n')) == header,
              "the checkpoint '" + path + "' belongs to other inputs of this job (the study file "
              "changed since it was written); delete it or run the study afresh, not resumed");
      // Rewritten without a cut-off last line, so that appends start on a line of their own.
      fd_ = ::open(path.c_str(), O_WRONLY | O_TRUNC, 0666);
      Require(fd_ >= 0, "cannot write the checkpoint '" + path + "'; check the directory's permissions");
      Write(all.substr(0, all.rfind('\n') + 1));
      return;
    }
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    Require(fd_ >= 0, "cannot write the checkpoint '" + path + "'; check the directory's permissions");
    Write(header + "\n");
  }
  ~Checkpoint() {
    if (fd_ >= 0) ::close(fd_);
  }
  Checkpoint(const Checkpoint&) = delete;
  Checkpoint& operator=(const Checkpoint&) = delete;
  void Append(const Json& record) { Write(record.dump() + "\n"); }

 private:
  void Write(const std::string& s) {
    size_t done = 0;
    while (done < s.size()) {
      const ssize_t w = ::write(fd_, s.data() + done, s.size() - done);
      if (w < 0) throw Error("cannot append to the checkpoint '" + path_ + "'; is the disk full?");
      done += static_cast<size_t>(w);
    }
  }
  std::string path_;
  int fd_ = -1;
};

Json VectorJson(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(JsonNumber(v[i]));
  return a;
}

// The inputs that decide a job's points, as one line: a checkpoint of other inputs is refused.
std::string Header(const StudyJob& job, const GridJobInputs& in, const SimulatorOptions& sim,
                   const Json& grid) {
  Json h;
  h["checkpoint"] = ToString(job.kind);
  h["job"] = job.name;
  h["model"] = in.model->name();
  h["parameters"] = VectorJson(in.p);
  h["state"] = VectorJson(in.y0);
  h["discrete_state"] = VectorJson(in.z0);
  h["integrator"] = {sim.rtol, sim.atol, sim.t_max, ToString(sim.method)};
  h["grid"] = grid;
  return h.dump();
}

// Runs one grid job's points with checkpoint, progress and the MPI split. `skeleton` has the
// result's names and size (for the records), `points` picks its point vector, `to_json` /
// `from_json` are the record functions, `mine` the process' share (null: all) and `compute` runs
// the scan layer with a control and the given points.
template <typename Point, typename Result, typename Points, typename ToJson, typename FromJson,
          typename Compute>
Result RunPoints(const GridJobRun& run, const std::string& header, Result skeleton,
                 Points points, ToJson to_json, FromJson from_json,
                 std::function<bool(long)> mine, Compute compute,
                 const std::function<void(GridControl<Point>*)>& configure = nullptr) {
  const long n = static_cast<long>(points(skeleton).size());
  std::vector<Json> records;
  // Only rank 0 keeps a checkpoint; a resumed MPI run gives the points on it to every rank.
  std::unique_ptr<Checkpoint> checkpoint;
  if (run.rank == 0) checkpoint = std::make_unique<Checkpoint>(run.checkpoint, header, run.resume, &records);
  if (run.ranks > 1) records = run.broadcast(records);
  GridControl<Point> control;
  std::vector<Point> given;
  if (!records.empty()) {
    control.done.assign(static_cast<size_t>(n), 0);
    for (const Json& r : records) {
      long k = -1;
      try {
        k = from_json(r, &skeleton);
      } catch (const Json::exception&) {  // a field of another JSON type ("strides": "43")
        DamagedCheckpoint(run.checkpoint, "has a record with a field of the wrong type");
      }
      control.done[static_cast<size_t>(k)] = 1;
    }
    given = points(skeleton);
  }
  long todo = 0;
  for (long k = 0; k < n; ++k) {
    todo += (control.done.empty() || !control.done[static_cast<size_t>(k)]) && (!mine || mine(k));
  }
  control.mine = mine;
  if (configure) configure(&control);
  long done = 0;
  std::vector<std::string> lines;  // this rank's records, for rank 0
  control.on_point = [&](long k, const Point& p) {
    points(skeleton)[static_cast<size_t>(k)] = p;
    const Json record = to_json(skeleton, k);
    if (checkpoint) checkpoint->Append(record);
    if (run.ranks > 1 && run.rank != 0) lines.push_back(record.dump());
    ++done;
    if (run.progress) run.progress(done, todo);
  };
  Result result = compute(control, given.empty() ? nullptr : &given);
  if (run.ranks > 1) {
    // Rank 0 gathers every other rank's records into its result (and its checkpoint).
    for (const std::string& line : run.gather(lines)) {
      const Json record = Json::parse(line);
      const long k = from_json(record, &result);
      (void)k;
      if (checkpoint) checkpoint->Append(record);
    }
  }
  return result;
}

std::function<bool(long)> Share(const GridJobRun& run, long row_length) {
  if (run.ranks <= 1) return nullptr;
  const long ranks = run.ranks, rank = run.rank;
  return [=](long k) { return (k / row_length) % ranks == rank; };
}

// A split sweep's column computed once: the rank of row j computes column point j and sends the
// column's start (the last converged column point: its index and record) to the rank of row
// j + 1. `names` gives the records their names (its points: the grid's size, else empty).
void HandOffColumn(const GridJobRun& run, long row_length, std::shared_ptr<SweepResult> names,
                   GridControl<SweepPoint>* control) {
  if (run.ranks <= 1 || !run.send || !run.receive) return;
  const long ranks = run.ranks;
  auto owner = [=](long k) { return static_cast<int>((k / row_length) % ranks); };
  control->send_start = [=, &run](long next, long start, const SweepPoint* point) {
    Json message = {{"next", next}, {"start", start}};
    if (point != nullptr) {
      names->points[static_cast<size_t>(start)] = *point;
      message["point"] = SweepPointToJson(*names, start);
      names->points[static_cast<size_t>(start)] = SweepPoint{};
    }
    run.send(owner(next), message.dump());
  };
  control->receive_start = [=, &run](long next, SweepPoint* point) {
    const Json message = Json::parse(run.receive(owner(next - row_length)));
    if (message.at("next").get<long>() != next) {
      throw Error("sweep: rank " + std::to_string(run.rank) + " expected the column's start for point " +
                  std::to_string(next) + " and received another");
    }
    const long start = message.at("start").get<long>();
    if (start >= 0) {
      if (SweepPointFromJson(message.at("point"), names.get()) != start) {
        throw Error("sweep: the column's start received does not match its index");
      }
      *point = std::move(names->points[static_cast<size_t>(start)]);
      names->points[static_cast<size_t>(start)] = SweepPoint{};
    }
    return start;
  };
}

}  // namespace

std::string GridCheckpointPath(const std::string& dir, const StudyJob& job) {
  return dir + "/" + job.name + ".checkpoint";
}

void CheckGridCheckpoint(const std::string& path, const StudyJob& job, const std::string& model) {
  std::string all;
  std::vector<Json> records;
  if (!ReadCheckpoint(path, &all, &records)) return;
  // The header's names (Header below); its inputs are known only when the job runs.
  Json header;
  try {
    header = Json::parse(all.substr(0, all.find('\n')));
  } catch (const Json::exception&) {
    DamagedCheckpoint(path, "has a damaged header line");
  }
  const auto is = [&](const char* key, const std::string& value) {
    return header.is_object() && header.contains(key) && header[key] == value;
  };
  if (!is("checkpoint", ToString(job.kind)) || !is("job", job.name) || !is("model", model)) {
    DamagedCheckpoint(path, "is not the checkpoint of job '" + job.name + "' (" + ToString(job.kind) +
                                " of model " + model + ")");
  }
}

void CheckGridJob(const StudyJob& job, const GridJobInputs& in, const SimulatorOptions& sim) {
  std::string why;
  switch (job.kind) {
    case StudyJobKind::kSweep: {
      const SweepOptions o = MakeSweep(job, sim, 0);
      Require(o.IsValid(&why), why);
      Eigen::VectorXd p = in.p;
      for (const SweepAxis& a : o.axes) {  // each axis' values in the model's range
        const int i = in.model->parameters().IndexOf(a.parameter);
        for (double v : a.values) {
          Eigen::VectorXd q = in.p;
          q[i] = v;
          in.model->CheckParameters(q.data());
        }
      }
      CycleFinder check(*in.model, o.cycle);  // names and options of the cycle search
      break;
    }
    case StudyJobKind::kBasin: {
      const BasinOptions o = MakeBasin(job, in, sim, 0);
      Require(o.IsValid(&why), why);
      break;
    }
    case StudyJobKind::kOrbitDiagram: {
      const OrbitDiagramOptions o = MakeOrbit(job, sim, 0);
      Require(o.IsValid(&why), why);
      const int i = in.model->parameters().IndexOf(o.parameter);
      for (double v : o.values) {
        Eigen::VectorXd q = in.p;
        q[i] = v;
        in.model->CheckParameters(q.data());
      }
      break;
    }
    default:
      throw InvalidArgument(job.where + ": not a grid job");
  }
}

GridJobResult RunGridJob(const StudyJob& job, const GridJobInputs& in, const SimulatorOptions& sim,
                         const GridJobRun& run) {
  const HybridModel& m = *in.model;
  std::vector<std::string> states, discrete;
  for (int i = 0; i < m.ny(); ++i) states.push_back(m.continuous_states()[i].name);
  for (int i = 0; i < m.nz(); ++i) discrete.push_back(m.discrete_states()[i].name);
  GridJobResult out;
  out.kind = job.kind;
  switch (job.kind) {
    case StudyJobKind::kSweep: {
      const SweepOptions o = MakeSweep(job, sim, run.threads);
      SweepResult skeleton;
      Json grid = Json::object();
      for (const SweepAxis& a : o.axes) {
        skeleton.parameters.push_back(a.parameter);
        skeleton.values.push_back(a.values);
        grid[a.parameter] = a.values;
      }
      // A one-parameter sweep's blocks decide its warm starts: a checkpoint of a sweep run as
      // one chain (an earlier binary) is refused rather than mixed with them.
      if (o.axes.size() == 1) grid["block"] = SweepRowLength(o);
      grid["floquet"] = ToString(o.cycle.floquet.method);
      grid["max_iterations"] = o.cycle.max_iterations;
      grid["residual_tolerance"] = o.cycle.residual_tolerance;
      skeleton.state_names = states;
      skeleton.discrete_state_names = discrete;
      for (const auto& x : m.outputs()) skeleton.output_names.push_back(x.name);
      skeleton.points.resize(static_cast<size_t>(o.Size()));
      SweepResult r = RunPoints<SweepPoint>(
          run, Header(job, in, sim, grid), skeleton,
          [](SweepResult& s) -> std::vector<SweepPoint>& { return s.points; }, SweepPointToJson,
          SweepPointFromJson, Share(run, SweepRowLength(o)),
          [&](const GridControl<SweepPoint>& c, const std::vector<SweepPoint>* given) {
            return Sweep(m, in.y0, in.z0, in.p, o, c, given);
          },
          [&](GridControl<SweepPoint>* c) {
            HandOffColumn(run, SweepRowLength(o), std::make_shared<SweepResult>(skeleton), c);
          });
      Logger().info("sweep {}: {} points, {} strides", job.name, r.points.size(), r.strides_simulated);
      if (run.ranks > 1) {
        // The whole sweep in every process: a later job may start from one of its points.
        std::vector<Json> all;
        if (run.rank == 0) {
          for (long k = 0; k < static_cast<long>(r.points.size()); ++k) all.push_back(SweepPointToJson(r, k));
        }
        const std::vector<Json> got = run.broadcast(all);
        if (run.rank != 0) {
          for (const Json& record : got) SweepPointFromJson(record, &r);
        }
      }
      out.sweep = r;
      break;
    }
    case StudyJobKind::kBasin: {
      const BasinOptions o = MakeBasin(job, in, sim, run.threads);
      BasinResult skeleton;
      skeleton.x_state = o.x_state;
      skeleton.y_state = o.y_state;
      skeleton.x = LinearValues(o.x_lo, o.x_hi, o.nx);
      skeleton.y = LinearValues(o.y_lo, o.y_hi, o.ny);
      skeleton.cells.resize(static_cast<size_t>(o.nx) * static_cast<size_t>(o.ny));
      Json grid = {{"x", {o.x_state, o.x_lo, o.x_hi, o.nx}}, {"y", {o.y_state, o.y_lo, o.y_hi, o.ny}},
                   {"max_strides", o.max_strides}, {"tolerance", o.tolerance}, {"max_period", o.max_period}};
      const BasinResult r = RunPoints<BasinCell>(
          run, Header(job, in, sim, grid), skeleton,
          [](BasinResult& s) -> std::vector<BasinCell>& { return s.cells; },
          [&](const BasinResult& s, long k) { return BasinCellToJson(s, states, k); },
          [&](const Json& j, BasinResult* s) { return BasinCellFromJson(j, states, s); },
          Share(run, 1), [&](const GridControl<BasinCell>& c, const std::vector<BasinCell>* given) {
            return Basin(m, in.y0, in.z0, in.p, o, c, given);
          });
      // The fraction again from the cells (MPI: rank 0's own count knew only its cells).
      BasinResult all = r;
      long returned = 0;
      for (const BasinCell& c : all.cells) returned += c.outcome == BasinOutcome::kReturns;
      all.return_fraction = static_cast<double>(returned) / static_cast<double>(all.cells.size());
      out.basin = std::move(all);
      out.cycle = in.y0;
      break;
    }
    case StudyJobKind::kOrbitDiagram: {
      const OrbitDiagramOptions o = MakeOrbit(job, sim, run.threads);
      OrbitDiagramResult skeleton;
      skeleton.parameter = o.parameter;
      StrideMapOptions mo = o.map;
      const StrideMap probe(m, mo);
      for (int i : probe.section_states()) skeleton.coordinates.push_back(states[static_cast<size_t>(i)]);
      skeleton.state_names = states;
      skeleton.discrete_state_names = discrete;
      skeleton.points.resize(o.values.size());
      Json grid = {{"values", o.values}, {"transient_strides", o.transient_strides},
                   {"recorded_strides", o.recorded_strides}, {"tolerance", o.tolerance},
                   {"max_period", o.max_period}, {"follow", o.follow}};
      // With follow the values form one chain: rank 0 runs it all.
      std::function<bool(long)> share = o.follow && run.ranks > 1
                                            ? std::function<bool(long)>([&run](long) { return run.rank == 0; })
                                            : Share(run, 1);
      const OrbitDiagramResult r = RunPoints<OrbitDiagramPoint>(
          run, Header(job, in, sim, grid), skeleton,
          [](OrbitDiagramResult& s) -> std::vector<OrbitDiagramPoint>& { return s.points; },
          OrbitPointToJson, OrbitPointFromJson, share,
          [&](const GridControl<OrbitDiagramPoint>& c, const std::vector<OrbitDiagramPoint>* given) {
            if (o.follow && run.rank != 0) return skeleton;  // rank 0 runs the chain
            return OrbitDiagram(m, in.y0, in.z0, in.p, o, c, given);
          });
      out.orbit_diagram = r;
      break;
    }
    default:
      throw InvalidArgument(job.where + ": not a grid job");
  }
  return out;
}


std::string GridJobPlot(const StudyJob& job, const HybridModel& m, const GridJobResult& r) {
  const std::string title = job.name + " (" + m.name() + ")";
  switch (r.kind) {
    case StudyJobKind::kSweep: return SweepToSvg(r.sweep, title);
    case StudyJobKind::kBasin: {
      const int ix = m.continuous_states().IndexOf(r.basin.x_state);
      const int iy = m.continuous_states().IndexOf(r.basin.y_state);
      return BasinToSvg(r.basin, r.cycle[ix], r.cycle[iy], title);
    }
    case StudyJobKind::kOrbitDiagram: return OrbitDiagramToSvg(r.orbit_diagram, title);
    default: throw InvalidArgument(job.where + ": not a grid job");
  }
}

GridJobFiles RenderGridJob(const StudyJob& job, const HybridModel& m, const GridJobResult& r) {
  std::vector<std::string> states;
  for (int i = 0; i < m.ny(); ++i) states.push_back(m.continuous_states()[i].name);
  GridJobFiles out;
  switch (r.kind) {
    case StudyJobKind::kSweep:
      out.document = SweepToJson(r.sweep);
      out.csv = SweepToCsv(r.sweep);
      break;
    case StudyJobKind::kBasin:
      out.document = BasinToJson(r.basin, states, r.cycle);
      out.csv = BasinToCsv(r.basin, states);
      break;
    case StudyJobKind::kOrbitDiagram:
      out.document = OrbitDiagramToJson(r.orbit_diagram);
      out.csv = OrbitDiagramToCsv(r.orbit_diagram);
      break;
    default:
      throw InvalidArgument(job.where + ": not a grid job");
  }
  out.svg = GridJobPlot(job, m, r);
  return out;
}

}  // namespace hybridgait
