// The pair kernels built for x86-64-v4 (CMakeLists.txt sets its -march).
#define SLOSHSPH_ISA_NS isa_x86_64_v4
#include "scheme/pair_kernels.ipp"
