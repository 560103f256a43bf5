#include <smc/report/samples_csv.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <charconv>
#include <fstream>

#include <smc/output/json_values.h>

namespace smc::report {

using namespace smc::compose;
using study::SampleRecord;
using namespace smc::output;

namespace {

namespace fs = std::filesystem;

double parse_double(const std::string& text, const std::string& where) {
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    throw Error(where + ": '" + text + "' is not a number");
  }
  return v;
}

bool parse_flag(const std::string& text, const std::string& where) {
  if (text != "0" && text != "1") throw Error(where + ": '" + text + "' is not 0 or 1");
  return text == "1";
}

SampleRecord parse_line(const MonteCarloJob& job, const std::string& line,
                        const std::string& where) {
  const std::vector<std::string> f = csv_fields(line);
  const std::size_t d = job.setup.parameters.size(), r = job.requirements.size(),
                    m = job.setup.metrics.size();
  const std::size_t noise = job.flights->noisy() ? 1 : 0;
  if (f.size() != 1 + noise + d + 2 + 2 + r + 1 + m) {
    throw Error(where + ": " + std::to_string(f.size()) + " fields, the header has " +
                std::to_string(1 + noise + d + 2 + 2 + r + 1 + m));
  }
  SampleRecord s;
  s.index = static_cast<std::size_t>(parse_double(f[0], where));
  std::size_t k = 1;
  if (noise) {
    std::int64_t seed = 0;
    const std::string& text = f[k++];
    const auto r = std::from_chars(text.data(), text.data() + text.size(), seed);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
      throw Error(where + ": '" + text + "' is not a noise seed");
    }
    s.noise_seed = seed;
  }
  for (std::size_t j = 0; j < d; ++j) s.values.push_back(parse_double(f[k++], where));
  if (f[k] != row_word(job.setup.design)) {
    throw Error(where + ": design '" + f[k] + "' is not this run's '" + row_word(job.setup.design) +
                "'");
  }
  ++k;
  s.design_kind = job.setup.design;
  s.design = f[k++];
  s.outcome = f[k++];
  s.settled = parse_flag(f[k++], where);
  for (std::size_t j = 0; j < r; ++j) s.met.push_back(parse_flag(f[k++], where));
  s.passed = parse_flag(f[k++], where);
  for (std::size_t j = 0; j < m; ++j, ++k) {
    s.metrics.push_back(f[k].empty() ? std::nullopt
                                     : std::optional<double>(parse_double(f[k], where)));
  }
  return s;
}

}  // namespace

std::string samples_header(const MonteCarloJob& job) {
  std::string out = "index";
  if (job.flights->noisy()) out += ",simulation.noise.seed";
  for (const UncertainKey& k : job.setup.parameters) out += "," + csv_field(k.key);
  out += ",design,design_fingerprint,outcome,settled";
  for (const std::string& r : job.requirements) out += "," + csv_field("met: " + r);
  out += ",passed";
  for (const std::string& m : job.setup.metrics) out += "," + csv_field(m);
  return out + "\n";
}

std::string sample_line(const SampleRecord& s) {
  std::string out = std::to_string(s.index);
  if (s.noise_seed) out += "," + std::to_string(*s.noise_seed);
  for (double v : s.values) {
    out += ",";
    append_round_trip(out, v);
  }
  out +=
      "," + row_word(s.design_kind) + "," + s.design + "," + s.outcome + (s.settled ? ",1" : ",0");
  for (bool m : s.met) out += m ? ",1" : ",0";
  out += s.passed ? ",1" : ",0";
  for (const std::optional<double>& m : s.metrics) {
    out += ",";
    if (m) append_round_trip(out, *m);
  }
  return out + "\n";
}

std::vector<SampleRecord> read_samples(const MonteCarloJob& job, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error("cannot read '" + file.string() + "' to resume");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = samples_header(job);
  if (text.compare(0, header.size(), header) != 0) {
    throw Error("'" + file.string() +
                "' is not this run's: its header differs (other keys, metrics or requirements); "
                "start a new run in another folder");
  }
  std::vector<SampleRecord> out;
  std::vector<double> drawn;
  for (std::size_t at = header.size(); at < text.size();) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;  // A line torn by the interruption.
    const std::string where = file.filename().string() + " line " + std::to_string(out.size() + 2);
    SampleRecord s = parse_line(job, text.substr(at, end - at), where);
    job.spec.sampler->draw(out.size(), drawn);
    if (s.index != out.size() || s.values != drawn) {
      throw Error(where + ": sample " + std::to_string(s.index) + " is not this plan's sample " +
                  std::to_string(out.size()) + "; start a new run in another folder");
    }
    out.push_back(std::move(s));
    at = end + 1;
  }
  return out;
}

}  // namespace smc::report
