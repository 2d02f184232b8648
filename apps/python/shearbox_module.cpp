// The Python module `shearbox` (docs/python.md): the configuration, one shear test, batches of tests
// on the project's runner, a series into a run folder, and the verification catalogue, for Python
// drivers of calibrations (YADE / GrainLearning style). The physics and the workflows are the
// project's own (model/); this file only converts between them and Python. Long calls release the GIL.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <omp.h>

#include "analysis/mohr_coulomb.hpp"
#include "catalogue/catalogue.hpp"
#include "contact/registry.hpp"
#include "experiments/load_train.hpp"
#include "io/parameters.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"
#include "runner/test_runner.hpp"
#include "runs/series.hpp"
#include "version.hpp"

namespace py = pybind11;
using dem::io::SeriesConfig;

namespace {

py::array_t<double> array_of(const std::vector<double>& v) { return py::array_t<double>(v.size(), v.data()); }

// A Python value as the TOML text of an override (`--set key=value`).
std::string toml_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return std::to_string(v.cast<long long>());
  if (py::isinstance<py::float_>(v)) return dem::io::format_number(v.cast<double>());
  if (py::isinstance<py::str>(v)) return "\"" + v.cast<std::string>() + "\"";
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string s = "[";
    for (const auto& item : v) s += (s.size() > 1 ? "," : "") + toml_text(item);
    return s + "]";
  }
  throw py::type_error("override value " + py::repr(v).cast<std::string>() +
                       ": allowed are bool, int, float, str and lists of them");
}

std::vector<std::string> overrides(const py::object& set) {
  std::vector<std::string> sets;
  if (set.is_none()) return sets;
  if (!py::isinstance<py::dict>(set)) throw py::type_error("set: a dict {\"section.key\": value} is expected");
  for (const auto& [k, v] : set.cast<py::dict>()) sets.push_back(k.cast<std::string>() + "=" + toml_text(v));
  return sets;
}

// The configuration with packing `seed` (None: the configuration's own).
SeriesConfig with_seed(SeriesConfig c, const py::object& seed) {
  if (!seed.is_none()) c.box.seed = seed.cast<unsigned>();
  return c;
}

// The records as numpy arrays, one per column, named as in timeseries.csv.
py::dict records_dict(const dem::ShearResult& r) {
  using Field = double (*)(const dem::ShearRecord&);
  static const std::pair<const char*, Field> columns[] = {
      {"time_s", [](const dem::ShearRecord& q) { return q.time_s; }},
      {"shear_displacement_m", [](const dem::ShearRecord& q) { return q.shear_displacement_m; }},
      {"shear_force_N", [](const dem::ShearRecord& q) { return q.shear_force_N; }},
      {"normal_force_N", [](const dem::ShearRecord& q) { return q.normal_force_N; }},
      {"dilation_m", [](const dem::ShearRecord& q) { return q.dilation_m; }},
      {"intact_bonds", [](const dem::ShearRecord& q) { return double(q.intact_bonds); }},
      {"disk_height_m", [](const dem::ShearRecord& q) { return q.disk_height_m; }},
      {"kinetic_energy_J", [](const dem::ShearRecord& q) { return q.kinetic_energy_J; }},
      {"max_overlap_ratio", [](const dem::ShearRecord& q) { return q.max_overlap_ratio; }}};
  py::dict d;
  for (const auto& [name, field] : columns) {
    std::vector<double> v;
    v.reserve(r.records.size());
    for (const auto& q : r.records) v.push_back(field(q));
    d[name] = array_of(v);
  }
  return d;
}

py::dict peak_dict(const dem::analysis::Peak& p) {
  py::dict d;
  d["peak_N"] = p.smoothed;
  d["peak_at_m"] = p.smoothed_at;
  d["raw_peak_N"] = p.raw;
  return d;
}

py::dict report_dict(const dem::SampleReport& r) {
  py::dict d;
  d["particles"] = r.particles;
  d["bed_height_m"] = r.bed_height_m;
  d["porosity"] = r.porosity;
  d["porosity_in_rings"] = r.porosity_in_rings;
  d["settled"] = r.settled;
  d["bonds_formed"] = r.bonds_formed;
  return d;
}

// The sample-shaping keys that runner::TestRunner's cache of settled packings tells apart: it keys them
// by seed, settling stiffness, contact radius, friction and rolling resistance (particles and walls), and forms the bonds per
// test. One Runner serves configurations that agree on every other sample key.
bool told_apart(const std::string& key) {
  static const std::vector<std::string> keys{"particles.seed", "material.shear_modulus", "material.poisson_ratio",
                                             "protocol.settle_shear_modulus", "bonds.contact_radius_factor",
                                             "contact.friction_particle", "contact.friction_wall",
                                             "extensions.rolling_resistance", "extensions.wall_rolling_resistance"};
  return key.rfind("bonds.", 0) == 0 || std::find(keys.begin(), keys.end(), key) != keys.end();
}

// A batch runner that keeps every settled sample across calls (runner::TestRunner): a calibration loop
// that changes only bond or test keys settles each packing once.
class Runner {
 public:
  explicit Runner(int threads) : runner_(threads) {}
  py::list shear(const SeriesConfig& cfg, const std::vector<double>& loads, const std::vector<unsigned>& seeds) {
    if (seeds.empty()) throw py::value_error("seeds: at least one packing is needed");
    dem::io::check_loads(cfg, loads, "loads");
    // A configuration whose packings the cache would confuse with the first call's is refused.
    if (!first_) {
      first_ = cfg;
    } else {
      std::vector<std::string> differ;
      for (const auto& line : dem::io::differing_keys(*first_, cfg, {dem::io::Stage::sample})) {
        const std::string key = line.substr(0, line.find(' '));
        if (!told_apart(key)) differ.push_back(line);
      }
      if (!differ.empty())
        throw py::value_error("this Runner settled its packings for another configuration (" + differ.front() +
                              "); a new Runner settles them for this one");
    }
    std::vector<dem::ShearBoxConfig> packings;
    for (unsigned s : seeds) {
      packings.push_back(cfg.box);
      packings.back().seed = s;
    }
    std::vector<std::vector<dem::runner::Curve>> curves;
    {
      py::gil_scoped_release free;
      curves = runner_.shear(packings, loads);
    }
    py::list out;
    for (std::size_t s = 0; s < seeds.size(); ++s)
      for (std::size_t l = 0; l < loads.size(); ++l) {
        const auto& c = curves[s][l];
        py::dict d = peak_dict(dem::analysis::find_peak(c.displacement_m, c.shear_force_N,
                                                        static_cast<std::size_t>(cfg.peak_window)));
        d["load_N"] = loads[l];
        d["seed"] = seeds[s];
        d["shear_displacement_m"] = array_of(c.displacement_m);
        d["shear_force_N"] = array_of(c.shear_force_N);
        d["dilation_m"] = array_of(c.dilation_m);
        out.append(d);
      }
    return out;
  }
  // The report of packing `seed`'s settled sample (settled now if this runner has not yet).
  py::dict sample(const SeriesConfig& cfg, unsigned seed) {
    dem::ShearBoxConfig c = cfg.box;
    c.seed = seed;
    dem::SampleReport r;
    {
      py::gil_scoped_release free;
      r = runner_.sample(c).report;
    }
    return report_dict(r);
  }
  int threads() const { return runner_.threads(); }
  std::size_t tests_run() const { return runner_.tests_run(); }

 private:
  dem::runner::TestRunner runner_;
  std::optional<SeriesConfig> first_;
};

// One test: prepared (or given) sample, loaded and sheared, on config.threads OpenMP threads.
py::dict run_test(const SeriesConfig& cfg, double load, const py::object& seed) {
  const SeriesConfig c = with_seed(cfg, seed);
  dem::io::check_loads(c, {load}, "normal_load_N");
  dem::ShearResult r;
  dem::SampleReport report;
  {
    py::gil_scoped_release free;
    const int before = omp_get_max_threads();
    omp_set_num_threads(c.threads);
    try {
      const dem::Sample sample = dem::prepare_sample(c.box);
      report = sample.report;
      r = dem::run_shear_test(sample, c.box, load);
    } catch (...) {
      omp_set_num_threads(before);
      throw;
    }
    omp_set_num_threads(before);
  }
  std::vector<double> x, f;
  for (const auto& q : r.records) {
    x.push_back(q.shear_displacement_m);
    f.push_back(q.shear_force_N);
  }
  py::dict d = peak_dict(dem::analysis::find_peak(x, f, static_cast<std::size_t>(c.peak_window)));
  d["load_N"] = load;
  d["seed"] = c.box.seed;
  d["sample"] = report_dict(report);
  d["bonds_at_shear_start"] = r.bonds_at_shear_start;
  d["bonds_broken"] = r.breaks.size();
  d["records"] = records_dict(r);
  return d;
}

py::dict run_series(const std::string& out, const std::string& config, const py::object& set, int seeds,
                    bool overwrite, const py::object& progress) {
  dem::runs::SeriesOptions o;
  o.out = out;
  o.config = config;
  o.sets = overrides(set);
  o.seeds = seeds;
  o.overwrite = overwrite;
  o.quiet = progress.is_none();
  dem::runs::Say say = [&progress](const std::string& line) {
    if (progress.is_none()) return;
    py::gil_scoped_acquire hold;
    progress(line);
  };
  dem::runs::SeriesOutcome r;
  {
    py::gil_scoped_release free;
    r = dem::runs::run_series(o, nullptr, say);
  }
  py::dict d;
  d["folder"] = r.folder.string();
  d["normal_loads_N"] = r.config.normal_loads;
  d["peak_mean_N"] = r.peaks.mean_N;
  d["peak_sd_N"] = r.peaks.sd_N;
  d["fitted"] = r.peaks.fitted;
  if (r.peaks.fitted) {
    d["cohesion_Pa"] = r.peaks.envelope.cohesion_Pa;
    d["friction_angle_deg"] = r.peaks.envelope.friction_angle_deg;
    d["r_squared"] = r.peaks.envelope.r_squared;
  }
  d["area_m2"] = r.area_m2;
  d["run_time_s"] = r.run_time_s;
  return d;
}

py::list verify(const std::string& law_name, const std::vector<std::string>& groups) {
  const auto law = dem::make_law(law_name);
  if (!law) {
    std::string names;
    for (const auto& n : dem::law_names()) names += (names.empty() ? "" : ", ") + n;
    throw py::value_error("law " + law_name + " is not a registered law; allowed: " + names);
  }
  std::vector<const dem::verification::Group*> chosen;
  for (const auto& name : groups) {
    std::string known;
    for (const auto& g : dem::verification::catalogue()) {
      if (g.name == name) chosen.push_back(&g);
      known += (known.empty() ? "" : ", ") + g.name;
    }
    if (chosen.empty() || chosen.back()->name != name)
      throw py::value_error("group " + name + " is not a catalogue group; allowed: " + known);
  }
  if (groups.empty())
    for (const auto& g : dem::verification::catalogue()) chosen.push_back(&g);
  py::list out;
  for (const auto* g : chosen) {
    std::vector<dem::verification::CaseResult> cases;
    {
      py::gil_scoped_release free;
      cases = g->run(*law);
    }
    for (const auto& c : cases) {
      py::dict d;
      d["group"] = g->name;
      d["name"] = c.name;
      d["quantity"] = c.quantity;
      d["expected"] = c.expected;
      d["measured"] = c.measured;
      d["tolerance"] = c.tolerance;
      d["pass"] = c.pass;
      out.append(d);
    }
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_shearbox, m) {
  m.doc() = "The shear-box DEM of this project from Python (docs/python.md)";
  m.attr("version") = std::string(dem::build::version);
  m.attr("commit") = std::string(dem::build::commit);
  m.attr("reference_law") = std::string(dem::reference_law_name);

  // Errors of the configuration keep their message (it names the key, the value and what is allowed).
  py::register_exception<dem::io::ConfigError>(m, "ConfigError", PyExc_ValueError);

  py::class_<SeriesConfig>(m, "Config", "A resolved shear-box configuration (the keys of docs/configuration.md)")
      .def("toml", [](const SeriesConfig& c) { return dem::io::to_toml(c); }, "The resolved configuration as TOML")
      // Read only: a changed value goes through load_config(set=...), which checks it (seed and the loads
      // are checked where they are used).
      .def_readwrite("normal_loads", &SeriesConfig::normal_loads, "[N]")
      .def_readonly("seeds", &SeriesConfig::seeds)
      .def_readonly("threads", &SeriesConfig::threads)
      .def_readonly("peak_window", &SeriesConfig::peak_window)
      .def_property(
          "seed", [](const SeriesConfig& c) { return c.box.seed; }, [](SeriesConfig& c, unsigned s) { c.box.seed = s; })
      .def_property_readonly("shear_area_m2", &dem::io::shear_area)
      .def(
          "test_protocol",
          [](const SeriesConfig& c, double load) {
            const dem::ShearBoxConfig t = dem::test_protocol(c.box, load);
            py::dict d;
            d["test_dt_s"] = dem::test_step(t);
            d["shear_speed_m_s"] = t.shear_speed;
            d["record_interval_s"] = t.record_interval;
            d["inertial_number"] = dem::inertial_number(t, t.shear_speed, load);
            return d;
          },
          py::arg("normal_load_N"),
          "The step, shear speed, record interval and inertial number a test at this load runs with (protocol.profile)")
      .def("__repr__", [](const SeriesConfig& c) {
        std::ostringstream o;
        o << "<shearbox.Config seed " << c.box.seed << ", " << c.normal_loads.size() << " load(s), " << c.seeds
          << " packing(s)>";
        return o.str();
      });

  m.def(
      "load_config",
      [](const std::string& path, const py::object& set) { return dem::io::load_series(path, overrides(set)); },
      py::arg("path") = "", py::arg("set") = py::none(),
      "The configuration in `path` (empty: the paper's default) with `set` overrides {\"section.key\": value}");
  m.def(
      "record_through_load_train",
      [](const SeriesConfig& c, double normal_load_N, const std::vector<double>& x, const std::vector<double>& f,
         const std::vector<double>& dilation) {
        if (x.size() != f.size() || (!dilation.empty() && dilation.size() != x.size()))
          throw py::value_error("record_through_load_train: displacement_m, shear_force_N (and dilation_m) must have the same length");
        const dem::RecordedCurve r = dem::record_through_load_train(c.box.extensions, normal_load_N, x, f, dilation);
        py::dict d;
        d["shear_displacement_m"] = array_of(r.displacement_m);
        d["shear_force_N"] = array_of(r.shear_force_N);
        d["dilation_m"] = array_of(r.dilation_m);
        return d;
      },
      py::arg("config"), py::arg("normal_load_N"), py::arg("displacement_m"), py::arg("shear_force_N"),
      py::arg("dilation_m") = std::vector<double>{},
      "A ring curve as the instruments record it through the configuration's load train (extensions: box_friction, "
      "machine_compliance, seating_offset; docs/diagnosis.md)");
  m.def("default_config_toml", &dem::io::default_shear_toml, "The default configuration, every key documented");
  m.def("laws", &dem::law_names, "The registered contact laws");
  m.def("run_test", &run_test, py::arg("config"), py::arg("normal_load_N"), py::arg("seed") = py::none(),
        "Prepares packing `seed` (None: config.seed), loads it with normal_load_N and shears it; returns the "
        "peak, the sample's report and the records as numpy arrays");
  m.def("run_series", &run_series, py::arg("out"), py::arg("config") = "", py::arg("set") = py::none(),
        py::arg("seeds") = 0, py::arg("overwrite") = false, py::arg("progress") = py::none(),
        "`shearbox series --out OUT` (every output of the command); progress(line) receives its console lines");
  m.def("verify", &verify, py::arg("law") = std::string(dem::reference_law_name),
        py::arg("groups") = std::vector<std::string>{}, "Runs the verification catalogue; one dict per case");

  py::class_<Runner>(m, "Runner",
                     "Runs batches of shear tests on `threads` threads and keeps every settled sample across calls")
      .def(py::init<int>(), py::arg("threads") = 2)
      .def("shear", &Runner::shear, py::arg("config"), py::arg("loads"), py::arg("seeds"),
           "Every (seed, load) test: peak, displacement, shear force and dilation as the instruments record them")
      .def("sample", &Runner::sample, py::arg("config"), py::arg("seed"),
           "The report of a packing's settled sample, as run_test gives it under `sample`")
      .def_property_readonly("threads", &Runner::threads)
      .def_property_readonly("tests_run", &Runner::tests_run);
}
