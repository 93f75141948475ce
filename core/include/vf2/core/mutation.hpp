#pragma once
// Numbered mutation points for the mutation test of the safety logic (`vf2hil mutants`,
// tools/vf2hil/mutants/). Only the mutant runner's own build of the affected sources defines
// VF2_MUTANTS; everywhere else VF2_MUTANT(n) is the constant `false`, so the production libraries
// contain no hook (the branches are removed at compile time). The list of mutants, with what each
// breaks, is tools/vf2hil/mutants/mutants.cpp.
#ifdef VF2_MUTANTS
namespace vf2 {
extern int g_active_mutant;  // 0 = none
}
#define VF2_MUTANT(n) (::vf2::g_active_mutant == (n))
#else
#define VF2_MUTANT(n) false
#endif
