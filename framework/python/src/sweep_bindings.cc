// smc.tune(), smc.compare() and smc.montecarlo(): the studies, on this process's threads, with
// Ctrl-C stopping them after the evaluations in flight. Each returns its JSON document as dicts and
// its tables as CSV text for the package to turn into columns.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <signal.h>

#include <atomic>
#include <optional>

#include "bindings.h"
#include "config_input.h"
#include "convert.h"

#include <smc/compose/compare_run.h>
#include <smc/compose/montecarlo_run.h>
#include <smc/compose/tune_run.h>
#include <smc/report/compare_files.h>
#include <smc/report/compare_report.h>
#include <smc/report/montecarlo_files.h>
#include <smc/report/montecarlo_report.h>
#include <smc/report/samples_csv.h>
#include <smc/report/tune_files.h>
#include <smc/report/tune_report.h>
#include <smc/report/tuned_toml.h>
#include <smc/study/montecarlo_statistics.h>

namespace smc::python {

namespace {

// Ctrl-C as `smc` takes it: while a study runs on the main thread with Python's own SIGINT
// handler in place, SIGINT sets the study's stop flag (the study ends after the evaluations
// in flight), and KeyboardInterrupt is raised once it has returned. On other threads, or with
// a handler of the user's, SIGINT is left alone.
class Interrupt {
 public:
  /// Call with the GIL held.
  Interrupt() {
    const py::module_ threading = py::module_::import("threading");
    const py::module_ signal = py::module_::import("signal");
    if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) return;
    if (!signal.attr("getsignal")(signal.attr("SIGINT")).is(signal.attr("default_int_handler"))) {
      return;
    }
    struct sigaction action = {};
    action.sa_handler = &Interrupt::on_signal;
    sigemptyset(&action.sa_mask);
    outer_ = active().exchange(&stop_);  // A study within a study: the inner one's flag.
    installed_ = sigaction(SIGINT, &action, &previous_) == 0;
    if (!installed_) active().store(outer_);
  }
  ~Interrupt() {
    if (!installed_) return;  // Only the call that took SIGINT gives it back.
    sigaction(SIGINT, &previous_, nullptr);
    active().store(outer_);
  }
  Interrupt(const Interrupt&) = delete;
  Interrupt& operator=(const Interrupt&) = delete;

  const std::atomic<bool>* flag() const { return &stop_; }
  bool stopped() const { return stop_; }
  /// Raises KeyboardInterrupt (call with the GIL held) when Ctrl-C stopped the study.
  void raise_if_stopped() const {
    if (stop_) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
      throw py::error_already_set();
    }
  }

 private:
  static std::atomic<std::atomic<bool>*>& active() {
    static std::atomic<std::atomic<bool>*> flag{nullptr};
    return flag;
  }
  static void on_signal(int) {
    if (std::atomic<bool>* stop = active().load()) stop->store(true);
  }

  std::atomic<bool> stop_{false};
  std::atomic<bool>* outer_ = nullptr;
  bool installed_ = false;
  struct sigaction previous_ = {};
};

std::optional<std::uint64_t> seed_of(py::handle seed) {
  if (seed.is_none()) return std::nullopt;
  return seed.cast<std::uint64_t>();
}

}  // namespace

void bind_sweeps(py::module_& m) {
  m.def(
      "_tune",
      [](const std::string& kind, py::handle payload, py::handle overrides, py::handle seed,
         std::size_t threads, const std::string& out, bool force) {
        const compose::Config config = read_config(kind, payload, overrides);
        const std::optional<std::uint64_t> chosen = seed_of(seed);
        Interrupt interrupt;
        nlohmann::json json;
        std::string verdict, tuned;
        {
          py::gil_scoped_release unlocked;
          const compose::TuneJob job =
              compose::prepare_tune(config, search_path(), chosen, study_threads(config, threads));
          const study::TuneResult result = compose::run_tune(job, {}, interrupt.flag());
          if (!interrupt.stopped()) {  // Stopped: KeyboardInterrupt, nothing to report.
            json = report::tuning_json(job, result);
            verdict = compose::tuning_verdict(job, result);
            tuned = report::tuned_toml(job, result);
            if (!out.empty()) (void)report::write_tuning(out, force, job, result);
          }
        }
        interrupt.raise_if_stopped();
        return py::dict(py::arg("json") = to_python(json), py::arg("verdict") = verdict,
                        py::arg("tuned_toml") = tuned);
      },
      py::arg("kind"), py::arg("payload"), py::arg("overrides"), py::arg("seed"),
      py::arg("threads"), py::arg("out"), py::arg("force"));

  m.def(
      "_compare",
      [](const std::string& kind, py::handle payload, py::handle overrides, std::size_t threads,
         const std::string& out, bool force) {
        const compose::Config config = read_config(kind, payload, overrides);
        Interrupt interrupt;
        nlohmann::json json;
        std::string markdown, csv;
        {
          py::gil_scoped_release unlocked;
          const compose::CompareJob job =
              compose::prepare_compare(config, search_path(), study_threads(config, threads));
          const study::CompareResult result = compose::run_compare(
              job, out.empty() ? study::CompareLog::kMetricsOnly : study::CompareLog::kTrajectory,
              {}, interrupt.flag());
          if (!interrupt.stopped()) {
            json = report::compare_json(job, result);
            markdown = report::compare_markdown(job, result);
            csv = report::compare_csv(job, result);
            if (!out.empty()) (void)report::write_compare(out, force, job, result);
          }
        }
        interrupt.raise_if_stopped();
        return py::dict(py::arg("json") = to_python(json), py::arg("markdown") = markdown,
                        py::arg("csv") = csv);
      },
      py::arg("kind"), py::arg("payload"), py::arg("overrides"), py::arg("threads"), py::arg("out"),
      py::arg("force"));

  m.def(
      "_montecarlo",
      [](const std::string& kind, py::handle payload, py::handle overrides, py::handle samples,
         py::handle seed, std::size_t threads, const std::string& out, bool force, bool resume) {
        const compose::Config config = read_config(kind, payload, overrides);
        const std::optional<std::size_t> count =
            samples.is_none() ? std::nullopt : std::optional(samples.cast<std::size_t>());
        const std::optional<std::uint64_t> chosen = seed_of(seed);
        Interrupt interrupt;
        nlohmann::json json;
        std::string markdown, csv;
        {
          py::gil_scoped_release unlocked;
          const compose::MonteCarloJob job = compose::prepare_montecarlo(
              config, search_path(), count, chosen, study_threads(config, threads));
          std::vector<study::SampleRecord> records;
          if (out.empty()) {
            (void)study::run_samples(job.spec, records, {}, interrupt.flag());
          } else {
            std::vector<std::string> notes;
            records = report::run_montecarlo(job, out, force, resume, notes, {}, interrupt.flag());
          }
          const study::MonteCarloStatistics report =
              study::montecarlo_statistics(job.spec, records);
          json = report::montecarlo_json(job, records, report);
          markdown = report::montecarlo_markdown(job, records, report);
          csv = report::samples_header(job);
          for (const study::SampleRecord& record : records) csv += report::sample_line(record);
        }
        interrupt.raise_if_stopped();
        return py::dict(py::arg("json") = to_python(json), py::arg("markdown") = markdown,
                        py::arg("csv") = csv);
      },
      py::arg("kind"), py::arg("payload"), py::arg("overrides"), py::arg("samples"),
      py::arg("seed"), py::arg("threads"), py::arg("out"), py::arg("force"), py::arg("resume"));
}

}  // namespace smc::python
