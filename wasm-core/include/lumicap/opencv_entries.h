#pragma once
// Counts the calls of the core's entry points that run OpenCV: ECC (alignEcc), the
// rotation registration, the bracket's alignment and calibration (AlignMTB, Debevec),
// the response model's fit to a table (ResponseModel::fromTable, an SVD solve) and the
// radiometry solve (RadiometryStore::solve, OpenCV's eigen when the response is solved).
// One count per instance of the core (a wasm module, a process), so a page can check that
// its main thread's core leaves this work to the worker's (issue #16, acceptance 3).
#include <cstdint>

namespace lumicap {

void countOpenCvEntry();
std::uint64_t openCvEntryCount();

}  // namespace lumicap
