// Linked into every program that links the smooth baseline (the objects of the OBJECT library
// trigrasp_smooth_mumps): MUMPS 5.5's DMUMPS_COMPUTE_MEMORY_SAVE, replaced.
//
// Why: at the end of every MUMPS call (analysis, factorisation, each solve) MUMPS 5.5 computes how
// large a saved instance would be (for its JOB=7 save, which Ipopt never uses), by walking its
// whole instance structure and comparing every member's name as a Fortran string. On the baseline's
// systems of a few dozen rows that walk costs more than the factorisation and the solve together
// (docs/performance.md's profile of an episode). MUMPS calls it through its PLT, so this definition
// in the program is the one bound. The sizes it returns are reported only (RINFO(7:8),
// RINFOG(17:18), KEEP8(55:58)); no factorisation, solve or pivot reads them, so every solve is the
// same to the last bit. CMake adds this file only when dmumps_c.h says MUMPS 5.5, whose routine has
// this signature (baselines/smooth_ipopt/CMakeLists.txt).
#include <cstdint>

extern "C" {

// Fortran: SUBROUTINE DMUMPS_COMPUTE_MEMORY_SAVE(id, FILE_SIZE, STRUC_SIZE), in module
// DMUMPS_SAVE_RESTORE; INTEGER(8) sizes, every argument by reference. The name is gfortran's
// for a module procedure (hence the leading underscores).
__attribute__((visibility("default"))) void __dmumps_save_restore_MOD_dmumps_compute_memory_save(
    void* /*id*/, std::int64_t* file_size, std::int64_t* struc_size) {
  *file_size = 0;
  *struc_size = 0;
}

// Whether the program carries the replacement (smooth_ipopt_test asks the dynamic linker which
// definition it binds).
__attribute__((visibility("default"))) int trigrasp_smooth_skips_mumps_save_size() { return 1; }

}  // extern "C"
