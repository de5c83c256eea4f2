#include "scheme/isa.hpp"

#include <array>
#include <cstdlib>
#include <fmt/format.h>
#include <stdexcept>
#include <string>
#include <vector>

namespace sloshsph {

#define SLOSHSPH_DECLARE_KERNELS(ns)                                                                                 \
  namespace ns {                                                                                                     \
  template <class Terms> void pair_rows(const PairFields<Terms::dim, typename Terms::Real>&,                         \
                                        const KernelConstants<typename Terms::Real, typename Terms::TermConstants>&, \
                                        const std::size_t*, const std::uint8_t*, std::size_t, std::size_t,           \
                                        typename Terms::Sums*);                                                      \
  }
SLOSHSPH_DECLARE_KERNELS(isa_x86_64_v2)
SLOSHSPH_DECLARE_KERNELS(isa_x86_64_v3)
SLOSHSPH_DECLARE_KERNELS(isa_x86_64_v4)
#undef SLOSHSPH_DECLARE_KERNELS

namespace {

constexpr std::array<Isa, 3> all = {Isa::x86_64_v2, Isa::x86_64_v3, Isa::x86_64_v4};

bool cpu_has(Isa isa) {
  __builtin_cpu_init();
  switch (isa) {
    case Isa::x86_64_v2:
      return true; // the binary's own baseline
    case Isa::x86_64_v3:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
    case Isa::x86_64_v4:
      return cpu_has(Isa::x86_64_v3) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512cd");
  }
  return false;
}

const std::vector<Isa>& supported() {
  static const std::vector<Isa> s = [] {
    std::vector<Isa> v;
    for (Isa isa : all)
      if (cpu_has(isa)) v.push_back(isa);
    return v;
  }();
  return s;
}

Isa from_environment() {
  const char* name = std::getenv("SLOSHSPH_ISA");
  if (!name || !*name) return supported().back();
  std::string choices;
  for (Isa isa : supported()) {
    if (isa_name(isa) == name) return isa;
    choices += fmt::format("{}'{}'", choices.empty() ? "" : ", ", isa_name(isa));
  }
  throw std::runtime_error(fmt::format(
      "SLOSHSPH_ISA = '{}' is not an instruction set this binary and CPU can run (choices: {})", name, choices));
}

Isa& current() {
  static Isa isa = from_environment();
  return isa;
}

} // namespace

std::string_view isa_name(Isa isa) {
  switch (isa) {
    case Isa::x86_64_v2:
      return "x86-64-v2";
    case Isa::x86_64_v3:
      return "x86-64-v3";
    case Isa::x86_64_v4:
      return "x86-64-v4";
  }
  return "?";
}

std::span<const Isa> supported_isas() { return supported(); }
Isa active_isa() { return current(); }

void select_isa(Isa isa) {
  if (!cpu_has(isa)) throw std::runtime_error(fmt::format("this CPU cannot run {}", isa_name(isa)));
  current() = isa;
}

// The function of the build for isa, among the three builds' (one switch for every kernel).
template <class Fn> Fn of_build(Isa isa, Fn v2, Fn v3, Fn v4) {
  switch (isa) {
    case Isa::x86_64_v2:
      return v2;
    case Isa::x86_64_v3:
      return v3;
    case Isa::x86_64_v4:
      return v4;
  }
  return v2;
}

template <class Terms> PairRowsFn<Terms> pair_rows_for(Isa isa) {
  return of_build<PairRowsFn<Terms>>(isa, &isa_x86_64_v2::pair_rows<Terms>, &isa_x86_64_v3::pair_rows<Terms>,
                                     &isa_x86_64_v4::pair_rows<Terms>);
}

#define SLOSHSPH_INSTANTIATE(...) template PairRowsFn<__VA_ARGS__> pair_rows_for<__VA_ARGS__>(Isa);
#define SLOSHSPH_INSTANTIATE_LISTS(Dim, Real)                        \
  SLOSHSPH_INSTANTIATE(terms::GradientTerms<Dim, Real, false>)       \
  SLOSHSPH_INSTANTIATE(terms::GradientTerms<Dim, Real, true, true>)  \
  SLOSHSPH_INSTANTIATE(terms::GradientTerms<Dim, Real, true, false>) \
  SLOSHSPH_INSTANTIATE(terms::RatesTerms<Dim, Real, false, false>)   \
  SLOSHSPH_INSTANTIATE(terms::RatesTerms<Dim, Real, false, true>)    \
  SLOSHSPH_INSTANTIATE(terms::RatesTerms<Dim, Real, true, false>)    \
  SLOSHSPH_INSTANTIATE(terms::RatesTerms<Dim, Real, true, true>)
SLOSHSPH_INSTANTIATE_LISTS(2, float)
SLOSHSPH_INSTANTIATE_LISTS(3, float)
SLOSHSPH_INSTANTIATE_LISTS(2, double)
SLOSHSPH_INSTANTIATE_LISTS(3, double)
#undef SLOSHSPH_INSTANTIATE_LISTS
#undef SLOSHSPH_INSTANTIATE

} // namespace sloshsph
