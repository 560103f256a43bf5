#include <smc/study/compare.h>

#include <smc/base/bytes.h>
#include <smc/base/error.h>
#include <smc/core/metric_paths.h>
#include <smc/core/result_codec.h>
#include <algorithm>
#include <chrono>

namespace smc::study {

namespace {

// The tasks of compare_task(), by the first number of their input.
constexpr std::uint64_t kTuneTask = 1, kCellTask = 2;

void encode(ByteWriter& out, const CompareTuning& t) {
  out.put_size(t.values.size());
  for (const auto& [key, value] : t.values) {
    out.put_string(key);
    out.put_double(value);
  }
  out.put_bool(t.feasible);
  out.put_double(t.objective);
  out.put_size(static_cast<std::uint64_t>(t.evaluations));
  out.put_string(t.failure);
}

CompareTuning decode_tuning(ByteReader& in) {
  CompareTuning t;
  for (std::uint64_t i = 0, n = in.get_count(16); i < n; ++i) {
    std::string key = in.get_string();
    t.values.emplace_back(std::move(key), in.get_double());
  }
  t.feasible = in.get_bool();
  t.objective = in.get_double();
  t.evaluations = static_cast<int>(in.get_size());
  t.failure = in.get_string();
  return t;
}

// Flies a cell whose tuning (if any) is done: the row's result and verdict, or its failure.
void fly_cell(const CompareCells& cells, const CompareTuning& tuning, CompareLog log,
              CompareRow& row) {
  if (!tuning.failure.empty()) {
    row.failure = tuning.failure;
    return;
  }
  cells.fly(tuning, log, row);
}

}  // namespace

std::optional<double> row_metric(const CompareRow& row, const std::string& path) {
  if (!row.failure.empty()) return std::nullopt;
  try {
    return metric_value(row.result.metrics, path);
  } catch (const InvalidArgument&) {
    return std::nullopt;
  }
}

Runner::Task compare_task(const CompareCells& cells, const std::atomic<bool>* stop) {
  return [&cells, stop](std::size_t index, const std::string& input) {
    ByteReader in(input);
    ByteWriter out;
    if (in.get_size() == kTuneTask) {
      const auto v = static_cast<std::size_t>(in.get_size());
      in.expect_done();
      encode(out, cells.tune(v, stop));
    } else {
      const CompareLog log = in.get_bool() ? CompareLog::kTrajectory : CompareLog::kMetricsOnly;
      const CompareTuning tuning = decode_tuning(in);
      in.expect_done();
      CompareRow row;
      row.variant = index / cells.scenarios();
      row.scenario = index % cells.scenarios();
      fly_cell(cells, tuning, log, row);
      out.put_string(row.failure);
      out.put_string(row.design);
      if (row.failure.empty()) {
        encode(out, row.result);
        encode(out, *row.verdict);
      }
    }
    return out.take();
  };
}

std::vector<CompareRank> rank_variants(const std::vector<CompareRow>& rows, std::size_t variants,
                                       std::size_t scenarios, const std::string& rank_by) {
  std::vector<CompareRank> ranking;
  for (std::size_t v = 0; v < variants; ++v) {
    CompareRank r{v, 0.0, 0, true, true};
    for (std::size_t k = 0; k < scenarios; ++k) {
      const CompareRow& row = rows.at(v * scenarios + k);
      r.stable_everywhere = r.stable_everywhere && row.stable();
      r.passes_everywhere = r.passes_everywhere && row.verdict && row.verdict->passed();
      std::optional<double> value;
      if (row.verdict && row.verdict->completed) value = row_metric(row, rank_by);
      if (!value || !r.worst) {
        r.worst.reset();
        continue;
      }
      if (k == 0 || *value > *r.worst) {
        r.worst = value;
        r.worst_scenario = k;
      }
    }
    ranking.push_back(r);
  }
  std::stable_sort(ranking.begin(), ranking.end(), [](const CompareRank& a, const CompareRank& b) {
    if (a.passes_everywhere != b.passes_everywhere) return a.passes_everywhere;
    if (a.worst.has_value() != b.worst.has_value()) return a.worst.has_value();
    return a.worst && *a.worst < *b.worst;
  });
  return ranking;
}

CompareResult run_compare(const CompareCells& cells, const std::string& rank_by, CompareLog log,
                          std::size_t threads,
                          const std::function<void(std::size_t, std::size_t)>& progress,
                          const std::atomic<bool>* stop, const Runner* runner) {
  const auto start = std::chrono::steady_clock::now();
  CompareResult out;
  const std::size_t variants = cells.variants(), scenarios = cells.scenarios();
  const std::size_t count = variants * scenarios;
  const auto stopped = [&] { return stop != nullptr && stop->load(); };
  out.tunings.resize(variants);
  std::vector<std::size_t> tuned;
  for (std::size_t v = 0; v < variants; ++v) {
    if (cells.tuned(v)) tuned.push_back(v);
  }
  const ThreadRunner local(threads);
  const Runner& on = runner != nullptr ? *runner : local;
  const Runner::Task task = compare_task(cells, stop);
  // Tunings in parallel, one thread each: a tuning's answer does not depend on its threads.
  bool complete = on.map(
      0, tuned.size(), task,
      [&](std::size_t i) {
        ByteWriter w;
        w.put_size(kTuneTask);
        w.put_size(tuned[i]);
        return w.take();
      },
      [&](std::size_t i, std::string&& bytes) {
        ByteReader in(bytes);
        out.tunings[tuned[i]] = decode_tuning(in);
        in.expect_done();
      },
      stop);
  out.rows.resize(count);
  std::size_t done = 0;
  for (std::size_t i = 0; i < count; ++i) {
    out.rows[i].variant = i / scenarios;
    out.rows[i].scenario = i % scenarios;
    cells.describe(out.tunings[out.rows[i].variant], out.rows[i]);
    out.rows[i].failure = "not flown: the comparison was stopped";
  }
  if (complete) {
    complete = on.map(
        0, count, task,
        [&](std::size_t i) {
          ByteWriter w;
          w.put_size(kCellTask);
          w.put_bool(log == CompareLog::kTrajectory);
          encode(w, out.tunings[i / scenarios]);
          return w.take();
        },
        [&](std::size_t i, std::string&& bytes) {
          CompareRow& row = out.rows[i];
          ByteReader in(bytes);
          row.failure = in.get_string();
          row.design = in.get_string();
          if (row.failure.empty()) {
            row.result = decode_result(in);
            row.verdict = decode_verdict(in);
          }
          in.expect_done();
          if (progress) progress(++done, count);
        },
        stop);
  }
  out.complete = complete && !stopped();
  out.ranking = rank_variants(out.rows, variants, scenarios, rank_by);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace smc::study
