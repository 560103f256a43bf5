#pragma once
// The loaded shared object of a generated controller. Internal to smc_codegen.

#include <smc/base/error.h>
#include <smc/codegen/sil.h>

#include <dlfcn.h>

#include <cstddef>

namespace smc::codegen {

class CompiledCode {
 public:
  using StateSize = std::size_t (*)();
  using Sizes = void (*)(int*, int*, int*, int*, int*);
  using Init = void (*)(void*);
  using Step = int (*)(void*, const double*, const double*, double*, double*);

  CompiledCode(GeneratedFolder folder, void* handle) : folder_(std::move(folder)), handle_(handle) {
    state_size_ = reinterpret_cast<StateSize>(::dlsym(handle_, "smc_sil_state_size"));
    const auto sizes = reinterpret_cast<Sizes>(::dlsym(handle_, "smc_sil_sizes"));
    init_ = reinterpret_cast<Init>(::dlsym(handle_, "smc_sil_init"));
    step_ = reinterpret_cast<Step>(::dlsym(handle_, "smc_sil_step"));
    if (!state_size_ || !sizes || !init_ || !step_) {
      ::dlclose(handle_);
      throw CodegenError(
          CodegenError::Kind::kCompileFailed,
          "the compiled controller of " + folder_.dir.string() + " lacks the adapter's symbols");
    }
    int n = 0, m = 0, p = 0, ns = 0, q = 0;
    sizes(&n, &m, &p, &ns, &q);
    if (n != folder_.n || m != folder_.m || p != folder_.p || ns != folder_.ns || q != folder_.q) {
      ::dlclose(handle_);
      throw CodegenError(CodegenError::Kind::kBadDirectory,
                         "the generated controller in " + folder_.dir.string() +
                             " has other sizes than its codegen.json: regenerate the folder");
    }
  }
  ~CompiledCode() { ::dlclose(handle_); }
  CompiledCode(const CompiledCode&) = delete;
  CompiledCode& operator=(const CompiledCode&) = delete;

  const GeneratedFolder& folder() const { return folder_; }
  std::size_t state_size() const { return state_size_(); }
  void init(void* state) const { init_(state); }
  /// `x`: the n states, or the q measured outputs of an output-feedback folder.
  int step(void* state, const double* x, const double* r, double* u, double* s) const {
    return step_(state, x, r, u, s);
  }

 private:
  GeneratedFolder folder_;
  void* handle_;
  StateSize state_size_ = nullptr;
  Init init_ = nullptr;
  Step step_ = nullptr;
};

}  // namespace smc::codegen
