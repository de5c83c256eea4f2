#pragma once
// The instruction set the vectorised pair kernels run with, chosen once at run time: the best this
// CPU has among the builds in the binary (x86-64-v2: SSE4.2; v3: AVX2; v4: AVX-512), or the one
// the environment variable SLOSHSPH_ISA names. Every choice gives the same bits
// (scheme/pair_kernels.hpp); only the speed differs.
#include "scheme/pair_kernels.hpp"

#include <span>
#include <string_view>

namespace sloshsph {

enum class Isa { x86_64_v2, x86_64_v3, x86_64_v4 };

std::string_view isa_name(Isa isa);
// The builds in this binary that this CPU can run, slowest first.
std::span<const Isa> supported_isas();
// The instruction set in use: the last supported one, or SLOSHSPH_ISA's (an unknown or unsupported
// name throws std::runtime_error naming the variable and the choices).
Isa active_isa();
// Chooses another (tests; throws if this CPU cannot run it).
void select_isa(Isa isa);

// The pair kernel of the build for isa; Terms: a terms::GradientTerms or terms::RatesTerms.
template <class Terms> PairRowsFn<Terms> pair_rows_for(Isa isa);

} // namespace sloshsph
