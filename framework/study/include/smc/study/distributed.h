#pragma once
/// @file distributed.h
/// How a study spreads over the ranks of a Cluster (smc/base/cluster.h): every rank prepares
/// the same job, the leader first; once the plugins it loaded are the same files on every
/// rank, the others, looking in the leader's plugin folders first; then every rank must have
/// loaded the leader's plugins and made the leader's job (its fingerprint). An error on any
/// rank stops every rank, with that rank's message, reported once by the leader. After that
/// the leader maps the study over cluster.runner() and the others serve() its tasks:
///
///     const std::unique_ptr<Cluster> cluster = ...;  // OneProcess, or cluster::join()
///     const Job job = study::prepare_on_every_rank<Job>(*cluster, make, plugins, print);
///     if (!cluster->leader()) return cluster->serve(task_of(job));
///     ... run the study with &cluster->runner() ...

#include <smc/base/cluster.h>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smc::study {

namespace detail {
/// prepare_on_every_rank() with the job held by the caller: `make` makes it, `plugins` and
/// `fingerprint` describe the job made (`plugins` gives {} before it is made).
void prepare_on_every_rank(const Cluster& cluster, const std::function<void()>& make,
                           const std::function<std::vector<std::filesystem::path>()>& plugins,
                           const std::function<std::string()>& fingerprint);
}  // namespace detail

/// Prepares the job on every rank of `cluster` (collective): the leader first, then, once
/// the `plugins` it resolved are the same files everywhere, the others, with the leader's
/// plugin folders first on their SMC_PLUGIN_PATH (so that a plant given by name resolves to
/// the file the leader loaded). Each rank's plugins and `fingerprint` are then compared with
/// the leader's. On one process this is make(), whose exception propagates as it is.
/// @param make prepares the job; the same call on every rank.
/// @param plugins the plugin libraries a job loaded, by absolute path.
/// @param fingerprint what must be the same on every rank for the job to be the same (the
///        configuration's text and the options that change the result).
/// @throws on the leader: its own exception from make(), or an Error naming the ranks that
///         failed to prepare, whose plugins are missing, differ or are other files, or whose
///         fingerprint differs. FollowerExit on the other ranks whenever the run stops.
template <class Job>
Job prepare_on_every_rank(
    const Cluster& cluster, const std::function<Job()>& make,
    const std::function<std::vector<std::filesystem::path>(const Job&)>& plugins,
    const std::function<std::string(const Job&)>& fingerprint) {
  std::optional<Job> job;
  detail::prepare_on_every_rank(
      cluster, [&] { job.emplace(make()); },
      [&] { return job ? plugins(*job) : std::vector<std::filesystem::path>{}; },
      [&] { return fingerprint(*job); });
  return std::move(*job);
}

}  // namespace smc::study
