// The compiled core of the Python package `ratchet` (python/ratchet/__init__.py
// wraps it; docs/python.md). It drives the engine exactly as the `ratchet`
// command does: the same scene parser and messages (ratchet/scene_io.h), the
// same run directory writer (headless/run_output.cpp: cycles.csv and
// series.csv bit for bit, checkpoints that `ratchet resume` continues) and
// the same offscreen renderer as `ratchet snapshot` (headless/snapshot_*,
// OSMesa only: docs/building.md §3). Long calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "exit_codes.h"
#include "output_units.h"
#include "ratchet/assets.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "run_output.h"
#ifdef RATCHET_PYTHON_RENDER
#include "osmesa_context.h"
#include "ratchet/draw/colormap.h"
#include "ratchet/run_dir.h"
#include "snapshot_cmd.h"
#include "snapshot_render.h"
#endif

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace ratchet;

namespace {

py::object g_scene_error, g_run_error;

// ---------------------------------------------------------------- scenes

// A scene argument as `ratchet run` takes it (headless/main.cpp,
// scene_from_args): a file, else a shipped name; a checkpoint is refused
// with the CLI's message.
Scene load_scene_arg(const std::string& arg, const std::optional<std::string>& assets) {
  const std::string path = assets ? find_scene(arg, *assets) : find_scene(arg);
  if (is_checkpoint(path))
    throw SceneError("'" + path + "' is a checkpoint, not a scene: continue its run with `ratchet resume DIR`, or "
                     "start from its packing with a scene that sets particles.packing = \"" + path + "\"");
  return load_scene(path);
}

py::dict scales_dict(const TimeScales& s) {
  py::dict d;
  d["t_s"] = s.t_s;
  d["dt"] = s.dt;
  d["dt_bound"] = s.dt_bound;
  d["dt_over_bound"] = s.dt / s.dt_bound;
  d["steps_per_cycle"] = s.steps_per_cycle;
  d["omega_max"] = s.omega_max;
  return d;
}

py::dict packing_dict(const PackingState& p) {
  py::dict d;
  d["phi"] = p.phi;
  d["phi_net"] = p.phi_net;
  d["z"] = p.z;
  d["z_nr"] = p.z_nr;
  d["rattler_fraction"] = p.rattler_fraction;
  d["overlap_mean"] = p.overlap_mean;
  d["rattlers"] = p.rattlers;
  return d;
}

// ---------------------------------------------------------------- records

// The columns of cycles.csv, in its order, with rattlers an integer as there.
#define RATCHET_CYCLE_DOUBLES(X)                                                                                   \
  X(t) X(gamma_p) X(rate) X(eps1) X(eps2) X(eps1_r) X(eps2_r) X(gamma_r) X(m_r) X(zeta) X(a_h) X(b_l) X(b_u)     \
  X(sliding_mean) X(sliding_peak) X(phi) X(z) X(work) X(d_kinetic) X(d_elastic) X(friction) X(viscous) X(imbalance)
#define RATCHET_SERIES_DOUBLES(X) \
  X(t) X(sigma1) X(sigma2) X(sigma1_wall) X(sigma2_wall) X(eps1) X(eps2) X(gamma) X(q) X(sliding) X(kinetic)

py::dict cycle_dict(const CycleRecord& c) {
  py::dict d;
  d["cycle"] = c.cycle;
#define X(f) d[#f] = c.f;
  RATCHET_CYCLE_DOUBLES(X)
#undef X
  d["rattlers"] = static_cast<int>(c.rattlers);
  d["z_nr"] = c.z_nr;
  d["overlap_mean"] = c.overlap_mean;
  d["ratchet_contacts"] = static_cast<int>(c.ratchet_contacts);
  for (const auto& [k, v] : {std::pair<const char*, double>{"ratchet_dissipation", c.ratchet_dissipation},
                             {"ratchet_age", c.ratchet_age}, {"ratchet_in_cells", c.ratchet_in_cells},
                             {"contacts_in_cells", c.contacts_in_cells}, {"a_c_peak", c.a_c_peak},
                             {"a_n_peak", c.a_n_peak}, {"a_c_end", c.a_c_end}, {"a_n_end", c.a_n_end}})
    d[k] = v;
  return d;
}

template <class T, class Rec, class F>
py::array_t<T> column(const std::vector<Rec>& v, F f) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  auto m = a.template mutable_unchecked<1>();
  for (std::size_t k = 0; k < v.size(); ++k) m(static_cast<py::ssize_t>(k)) = f(v[k]);
  return a;
}

py::dict cycle_columns(const std::vector<CycleRecord>& v) {
  py::dict d;
  d["cycle"] = column<std::int64_t>(v, [](const CycleRecord& c) { return c.cycle; });
#define X(f) d[#f] = column<double>(v, [](const CycleRecord& c) { return c.f; });
  RATCHET_CYCLE_DOUBLES(X)
#undef X
  d["rattlers"] = column<std::int64_t>(v, [](const CycleRecord& c) { return static_cast<int>(c.rattlers); });
  d["z_nr"] = column<double>(v, [](const CycleRecord& c) { return c.z_nr; });
  d["overlap_mean"] = column<double>(v, [](const CycleRecord& c) { return c.overlap_mean; });
  d["ratchet_contacts"] = column<std::int64_t>(v, [](const CycleRecord& c) { return static_cast<int>(c.ratchet_contacts); });
  d["ratchet_dissipation"] = column<double>(v, [](const CycleRecord& c) { return c.ratchet_dissipation; });
  d["ratchet_age"] = column<double>(v, [](const CycleRecord& c) { return c.ratchet_age; });
  d["ratchet_in_cells"] = column<double>(v, [](const CycleRecord& c) { return c.ratchet_in_cells; });
  d["contacts_in_cells"] = column<double>(v, [](const CycleRecord& c) { return c.contacts_in_cells; });
  d["a_c_peak"] = column<double>(v, [](const CycleRecord& c) { return c.a_c_peak; });
  d["a_n_peak"] = column<double>(v, [](const CycleRecord& c) { return c.a_n_peak; });
  d["a_c_end"] = column<double>(v, [](const CycleRecord& c) { return c.a_c_end; });
  d["a_n_end"] = column<double>(v, [](const CycleRecord& c) { return c.a_n_end; });
  return d;
}

py::dict series_columns(const std::vector<SeriesSample>& v) {
  py::dict d;
#define X(f) d[#f] = column<double>(v, [](const SeriesSample& s) { return s.f; });
  RATCHET_SERIES_DOUBLES(X)
#undef X
  return d;
}

// The arrays of a Snapshot without copying them again: numpy views on its
// vectors, kept alive by a capsule that owns the Snapshot.
template <class T>
py::array view_of(const std::vector<T>& v, const py::capsule& owner) {
  return py::array_t<T>({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), owner);
}

py::dict state_dict(Snapshot&& snap) {
  auto* s = new Snapshot(std::move(snap));
  py::capsule owner(s, [](void* p) { delete static_cast<Snapshot*>(p); });
  py::dict d;
  d["time"] = s->time;
  d["t_s"] = s->time_s;
  d["cycle"] = s->cycle;
  d["phase"] = s->phase == 0 ? "preparation" : "loading";
  d["box"] = py::make_tuple(s->box_w, s->box_h);
  d["sigma"] = py::make_tuple(s->sigma1, s->sigma2);
  d["sigma_wall"] = py::make_tuple(s->sigma1_wall, s->sigma2_wall);
  d["p0"] = s->p0;
  d["x"] = view_of(s->x, owner);
  d["y"] = view_of(s->y, owner);
  d["r"] = view_of(s->r, owner);
  d["phi"] = view_of(s->phi, owner);
  d["vx"] = view_of(s->vx, owner);
  d["vy"] = view_of(s->vy, owner);
  d["omega"] = view_of(s->omega, owner);
  d["z"] = view_of(s->z, owner);
  d["dx"] = view_of(s->dx, owner);
  d["dy"] = view_of(s->dy, owner);
  d["rattler"] = view_of(s->rattler, owner);
  d["contacts"] = py::array_t<SnapshotContact>({static_cast<py::ssize_t>(s->contacts.size())},
                                               {static_cast<py::ssize_t>(sizeof(SnapshotContact))},
                                               s->contacts.data(), owner);
  return d;
}

// ---------------------------------------------------------------- the GIL

// While the engine runs without the GIL, Ctrl-C (and any Python signal
// handler) is looked at every `kSignalEvery` wall seconds.
constexpr double kSignalEvery = 0.1;

struct SignalPoll {
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  bool raised = false;
  // Called without the GIL; true when a Python exception is now pending.
  bool operator()() {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last).count() < kSignalEvery) return false;
    last = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) raised = true;
    return raised;
  }
};

// ---------------------------------------------------------------- Simulation

class PySimulation {
 public:
  // A new run of `scene`; with `out`, the run directory of `ratchet run --out`.
  PySimulation(const Scene& scene, const std::optional<std::string>& out, bool force) {
    Scene s = scene;
    validate(s);
    sim_ = std::make_unique<Simulation>(s);
    if (out) out_ = std::make_unique<RunOutput>(RunOutput::create(*out, *sim_, force));
  }
  // A checkpoint, as `ratchet snapshot CHECKPOINT` reads it (the series.csv
  // beside it, when there is one, gives the plots their history).
  static std::unique_ptr<PySimulation> load(const std::string& path) {
    auto p = std::unique_ptr<PySimulation>(new PySimulation());
    p->sim_ = std::make_unique<Simulation>(load_checkpoint_input(path));
#ifdef RATCHET_PYTHON_RENDER
    const fs::path csv = fs::path(path).parent_path() / "series.csv";
    if (fs::exists(csv)) p->series_ = run_dir::read_series(csv.string(), p->sim_->time());
#endif
    p->attach_sink();
    return p;
  }
  // `ratchet resume DIR`: the files cut back to the checkpoint, then appended.
  static std::unique_ptr<PySimulation> resume(const std::string& dir) {
    auto p = std::unique_ptr<PySimulation>(new PySimulation());
    std::map<std::string, std::int64_t> meta;
    RunOutput out = RunOutput::reopen(dir);
    p->sim_ = std::make_unique<Simulation>(load_checkpoint_input(out.checkpoint_path(), &meta));
    out.truncate_to(meta, p->sim_->scene().analysis.persistence_lags, p->sim_->cycles().size());
    p->out_ = std::make_unique<RunOutput>(std::move(out));
#ifdef RATCHET_PYTHON_RENDER
    const fs::path csv = fs::path(dir) / "series.csv";
    if (fs::exists(csv)) p->series_ = run_dir::read_series(csv.string(), p->sim_->time());
#endif
    p->attach_sink();
    return p;
  }

  void prepare() {
    auto lock = guard();
    if (sim_->prepared()) throw std::invalid_argument("the simulation is prepared already");
    SignalPoll poll;
    {
      py::gil_scoped_release nogil;
      try {
        sim_->prepare([&](double) { return !poll(); });
      } catch (const RunError& e) {
        if (!poll.raised) {
          if (out_) out_->summary(*sim_, 0.0, std::string("failed in preparation: ") + e.what());
          throw;
        }
      }
    }
    if (poll.raised) {
      if (out_) out_->summary(*sim_, 0.0, "interrupted in preparation");
      throw py::error_already_set();
    }
    if (out_) out_->prepared(*sim_);
    attach_sink();
  }

  bool prepared() const { return sim_->prepared(); }

  bool step() {
    auto lock = guard();
    require_prepared("step()");
    return one_step();
  }

  // Runs until `target` completed cycles (or, with `one`, to the end of the
  // current cycle), the GIL released; outputs, checkpoints and failures as
  // in `ratchet run` (headless/main.cpp, drive). Returns the new records.
  py::list run_to(int target, bool to_cycle_end) {
    auto lock = guard();
    require_prepared(to_cycle_end ? "run_cycle()" : "run()");
    const std::size_t first = sim_->cycles().size();
    const auto t0 = std::chrono::steady_clock::now();
    const std::int64_t steps0 = sim_->total_steps();
    SignalPoll poll;
    std::string failure;
    bool failed_run = false;
    {
      py::gil_scoped_release nogil;
      try {
        if (to_cycle_end) {
          while (!one_step())
            if ((sim_->step_in_cycle() & 1023) == 0 && poll()) break;
        } else {
          while (sim_->cycle() < target) {
            one_step();
            if ((sim_->step_in_cycle() & 1023) == 0 && poll()) break;
          }
        }
      } catch (const RunError& e) {
        failed_run = true;
        failure = e.what();
      }
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = secs > 0 ? static_cast<double>(sim_->total_steps() - steps0) / secs : 0.0;
      steps_per_s_ = rate;
      if (out_) {
        if (failed_run) {
          out_->summary(*sim_, rate, "failed: " + failure);
        } else {
          // As at the CLI's exit, also when interrupted mid-cycle: resume
          // continues the same cycle bit-exactly.
          out_->checkpoint(*sim_);
          out_->summary(*sim_, rate, poll.raised ? "interrupted" : "finished");
        }
      }
    }
    if (failed_run) throw RunError(failure);
    if (poll.raised) throw py::error_already_set();
    py::list l;
    for (std::size_t k = first; k < sim_->cycles().size(); ++k) l.append(cycle_dict(sim_->cycles()[k]));
    return l;
  }

  py::list run(std::optional<int> cycles) {
    const int target = cycles ? sim_->cycle() + *cycles : sim_->scene().loading.cycles;
    if (cycles && *cycles < 0) throw std::invalid_argument("cycles must be 0 or more, not " + std::to_string(*cycles));
    return run_to(target, false);
  }

  // Checkpoints: into the run directory (what `ratchet resume` reads, with
  // the CSV sizes) or, with a path, a plain checkpoint file.
  void save_checkpoint(const std::optional<std::string>& path) {
    auto lock = guard();
    py::gil_scoped_release nogil;
    if (path) sim_->save_checkpoint(*path);
    else if (out_) out_->checkpoint(*sim_);
    else throw std::invalid_argument("save_checkpoint() needs a path: this simulation writes no run directory");
  }

  py::dict state(bool contacts) {
    auto lock = guard();
    return state_dict(sim_->snapshot(contacts));
  }
  py::dict cycles() {
    auto lock = guard();
    return cycle_columns(sim_->cycles());
  }
  py::dict series() {
    auto lock = guard();
    return series_columns(series_);
  }
  py::object last_cycle() {
    auto lock = guard();
    if (sim_->cycles().empty()) return py::none();
    return cycle_dict(sim_->cycles().back());
  }
  py::dict regime() {
    auto lock = guard();
    const Regime r = sim_->regime();
    py::dict d;
    d["name"] = r.name;
    d["rate"] = r.rate;
    d["rate_error"] = r.rate_error;
    d["gamma_r"] = r.gamma_r;
    d["reason"] = r.reason;
    return d;
  }
  std::string scene_json() {
    auto lock = guard();
    return scene_to_json(sim_->scene());
  }
  // Live changes (the viewer's panels): what the engine can take between steps.
  void update_scene(const Scene& s) {
    auto lock = guard();
    sim_->update_scene(s);
  }

  int cycle() { auto lock = guard(); return sim_->cycle(); }
  long long step_in_cycle() { auto lock = guard(); return sim_->step_in_cycle(); }
  double time() { auto lock = guard(); return sim_->time(); }
  std::int64_t total_steps() { auto lock = guard(); return sim_->total_steps(); }
  std::string state_hash() {
    auto lock = guard();
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(sim_->state_hash()));
    return hash;
  }
  py::dict scales() { auto lock = guard(); return scales_dict(sim_->scales()); }
  py::dict packing_state() { auto lock = guard(); return packing_dict(sim_->packing_state()); }
  py::dict prepared_state() { auto lock = guard(); return packing_dict(sim_->prepared_state()); }
  std::optional<std::string> out_dir() const {
    if (!out_) return std::nullopt;
    return out_->dir();
  }
  double steps_per_s() const { return steps_per_s_; }

#ifdef RATCHET_PYTHON_RENDER
  // What `ratchet snapshot` draws of a simulation (snapshot_cmd.cpp, load_view_data).
  ViewData view_data() {
    auto lock = guard();
    ViewData d;
    d.snapshot = sim_->snapshot(true);
    d.series = series_;
    d.cycles = sim_->cycles();
    d.period = sim_->scene().loading.t0 * sim_->scales().t_s;
    d.title = sim_->scene().name;
    return d;
  }
#endif

 private:
  PySimulation() = default;

  // One thread at a time: a second Python thread calling in while the
  // engine runs gets an error rather than a data race.
  std::unique_lock<std::mutex> guard() {
    std::unique_lock<std::mutex> l(mutex_, std::try_to_lock);
    if (!l.owns_lock()) throw std::runtime_error("the simulation is busy in another thread (run, prepare or step)");
    return l;
  }
  void require_prepared(const char* what) const {
    if (!sim_->prepared())
      throw std::invalid_argument(std::string(what) + ": prepare() first (the isotropic compression to rest at P0)");
  }
  void attach_sink() {
    sim_->set_series_sink([this](const SeriesSample& s) {
      series_.push_back(s);
      if (out_) out_->series(s);
    });
  }
  // One step and, at a cycle's end, the outputs `ratchet run` writes then.
  bool one_step() {
    if (!sim_->step()) return false;
    if (out_) {
      const Scene& sc = sim_->scene();
      out_->cycle(sim_->cycles().back());
      out_->fields(*sim_);
      if (sc.output.vtk_every > 0 && sim_->cycle() % sc.output.vtk_every == 0) out_->vtk(*sim_);
      if (sc.output.checkpoint_every > 0 && sim_->cycle() % sc.output.checkpoint_every == 0) out_->checkpoint(*sim_);
    }
    return true;
  }

  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<RunOutput> out_;
  std::vector<SeriesSample> series_;
  double steps_per_s_ = 0.0;
  std::mutex mutex_;
};

// ---------------------------------------------------------------- pictures

#ifdef RATCHET_PYTHON_RENDER
// One OffscreenRenderer at a time in the process (docs/building.md §8).
std::mutex g_render_mutex;

struct RenderRequest {
  SnapshotView view;
  draw::DrawParams params;
  int w = 0, h = 0;
};

// The checks of `ratchet snapshot` (run_snapshot), with its messages.
RenderRequest render_request(const std::string& view, const std::string& color, const std::string& size,
                             double magnification) {
  RenderRequest r;
  if (!parse_view(view, r.view))
    throw std::invalid_argument("--view '" + view + "': expected one of " + view_names());
  r.params = default_params(r.view);
  if (!color.empty() && !draw::parse_color_field(color, r.params.color))
    throw std::invalid_argument("--color '" + color +
                                "': expected radius, rotation, coordination, displacement, vorticity or uniform");
  if (magnification < 0) throw std::invalid_argument("--magnification must be 0 or more");
  r.params.vortex_magnification = magnification;
  parse_size(size, r.w, r.h);
  check_view_size(r.view, r.w, r.h, "--size");
  return r;
}

py::array_t<std::uint8_t> to_numpy(RenderedImage&& img) {
  auto* v = new std::vector<std::uint8_t>(std::move(img.rgb));
  py::capsule owner(v, [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); });
  return py::array_t<std::uint8_t>({static_cast<py::ssize_t>(img.height), static_cast<py::ssize_t>(img.width),
                                    static_cast<py::ssize_t>(3)},
                                   v->data(), owner);
}

RenderedImage render_locked(const ViewData& data, const RenderRequest& r) {
  std::lock_guard<std::mutex> l(g_render_mutex);
  return render_offscreen(data, r.view, r.w, r.h, r.params);
}

py::array_t<std::uint8_t> render_sim(PySimulation& sim, const std::string& view, const std::string& color,
                                     const std::string& size, double magnification, const std::optional<std::string>& out) {
  const RenderRequest r = render_request(view, color, size, magnification);
  if (out) check_writable(*out);
  const ViewData data = sim.view_data();
  RenderedImage img;
  {
    py::gil_scoped_release nogil;
    img = render_locked(data, r);
    if (out) write_png(*out, img.width, img.height, img.rgb);
  }
  return to_numpy(std::move(img));
}

// `ratchet snapshot INPUT ...` itself: load_view_data and render_offscreen.
py::array_t<std::uint8_t> snapshot_input(const std::string& input, const std::string& view, const std::string& color,
                                         const std::string& size, double magnification, int cycles,
                                         const std::vector<std::string>& sets, const std::optional<std::string>& out) {
  const RenderRequest r = render_request(view, color, size, magnification);
  if (cycles < 0) throw std::invalid_argument("--cycles must be 0 or more");
  SnapshotOptions o;
  o.input = input;
  o.sets = sets;
  o.cycles = cycles;
  o.quiet = true;
  if (out) check_writable(*out);
  RenderedImage img;
  {
    py::gil_scoped_release nogil;
    const ViewData data = load_view_data(o, view_needs(r.view, r.params));
    img = render_locked(data, r);
    if (out) write_png(*out, img.width, img.height, img.rgb);
  }
  return to_numpy(std::move(img));
}
#endif

}  // namespace

PYBIND11_MODULE(_ratchet, m) {
  m.doc() = "The compiled core of the ratchet package (see docs/python.md)";
  m.attr("version") = RATCHET_VERSION;
  PYBIND11_NUMPY_DTYPE(SnapshotContact, i, j, fn, ft, nx, ny, cx, cy, sliding);
#ifdef RATCHET_PYTHON_RENDER
  m.attr("have_renderer") = true;
#else
  m.attr("have_renderer") = false;
#endif

  // Bad input is a ValueError carrying the CLI's message; a failed run a RuntimeError.
  g_scene_error = py::reinterpret_borrow<py::object>(
      PyErr_NewExceptionWithDoc("ratchet.InputError",
                                "Bad input (scene, key, value, file, argument): the message is the ratchet command's.",
                                PyExc_ValueError, nullptr));
  g_run_error = py::reinterpret_borrow<py::object>(
      PyErr_NewExceptionWithDoc("ratchet.RunError",
                                "The run itself failed (a non-finite state, a blow-up, no rest reached).",
                                PyExc_RuntimeError, nullptr));
  m.attr("InputError") = g_scene_error;
  m.attr("RunError") = g_run_error;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      PyErr_SetString(g_scene_error.ptr(), e.what());
    } catch (const RunError& e) {
      PyErr_SetString(g_run_error.ptr(), e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(g_scene_error.ptr(), e.what());
    }
  });

  m.def("assets_dir", [] { return assets_dir(); }, "where the shipped scenes are (ratchet/assets.h)");

  py::class_<Scene>(m, "CoreScene")
      .def_static("load", &load_scene_arg, py::arg("arg"), py::arg("assets") = py::none())
      .def_static("parse", [](const std::string& text, const std::string& origin) { return parse_scene(text, origin); },
                  py::arg("text"), py::arg("origin") = "scene")
      .def("apply", [](Scene& s, const std::string& a) { apply_override(s, a); })
      .def("validate", [](const Scene& s) { validate(s); })
      .def("to_json", [](const Scene& s) { return scene_to_json(s); })
      .def("time_scales", [](const Scene& s) { return scales_dict(Simulation::time_scales(s)); })
      .def("copy", [](const Scene& s) { return Scene(s); });
  m.def("scene_schema", &scene_schema);
  m.def("output_units", [] { return output_units().dump(); }, "summary.json's units map (headless/output_units.h)");

  py::class_<PySimulation>(m, "CoreSimulation")
      .def(py::init<const Scene&, const std::optional<std::string>&, bool>(), py::arg("scene"),
           py::arg("out") = py::none(), py::arg("force") = false)
      .def_static("load", &PySimulation::load)
      .def_static("resume", &PySimulation::resume)
      .def("prepare", &PySimulation::prepare)
      .def_property_readonly("prepared", &PySimulation::prepared)
      .def("step", &PySimulation::step)
      .def("run", &PySimulation::run, py::arg("cycles") = py::none())
      .def("run_cycle", [](PySimulation& s) { return s.run_to(0, true); })
      .def("save_checkpoint", &PySimulation::save_checkpoint, py::arg("path") = py::none())
      .def("state", &PySimulation::state, py::arg("contacts") = true)
      .def("cycles", &PySimulation::cycles)
      .def("series", &PySimulation::series)
      .def("last_cycle", &PySimulation::last_cycle)
      .def("regime", &PySimulation::regime)
      .def("scene_json", &PySimulation::scene_json)
      .def("update_scene", &PySimulation::update_scene)
      .def_property_readonly("cycle", &PySimulation::cycle)
      .def_property_readonly("step_in_cycle", &PySimulation::step_in_cycle)
      .def_property_readonly("time", &PySimulation::time)
      .def_property_readonly("total_steps", &PySimulation::total_steps)
      .def_property_readonly("state_hash", &PySimulation::state_hash)
      .def_property_readonly("scales", &PySimulation::scales)
      .def_property_readonly("out", &PySimulation::out_dir)
      .def_property_readonly("steps_per_s", &PySimulation::steps_per_s)
      .def("packing_state", &PySimulation::packing_state)
      .def("prepared_state", &PySimulation::prepared_state)
#ifdef RATCHET_PYTHON_RENDER
      .def("render", &render_sim, py::arg("view"), py::arg("color"), py::arg("size"), py::arg("magnification"),
           py::arg("out"))
#endif
      ;
#ifdef RATCHET_PYTHON_RENDER
  m.def("snapshot", &snapshot_input, py::arg("input"), py::arg("view"), py::arg("color"), py::arg("size"),
        py::arg("magnification"), py::arg("cycles"), py::arg("sets"), py::arg("out"));
  m.def("view_names", [] { return view_names(); });
  m.def("write_png", [](const std::string& path, py::array_t<std::uint8_t, py::array::c_style> a) {
    if (a.ndim() != 3 || a.shape(2) != 3) throw std::invalid_argument("write_png: expected an (H, W, 3) uint8 array");
    const auto h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
    std::vector<std::uint8_t> rgb(a.data(), a.data() + a.size());
    check_writable(path);
    py::gil_scoped_release nogil;
    write_png(path, w, h, rgb);
  });
#endif
}
