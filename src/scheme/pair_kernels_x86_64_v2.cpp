// The pair kernels built for x86-64-v2 (CMakeLists.txt sets its -march).
#define SLOSHSPH_ISA_NS isa_x86_64_v2
#include "scheme/pair_kernels.ipp"
