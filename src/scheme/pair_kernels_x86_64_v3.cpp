// The pair kernels built for x86-64-v3 (CMakeLists.txt sets its -march).
#define SLOSHSPH_ISA_NS isa_x86_64_v3
#include "scheme/pair_kernels.ipp"
