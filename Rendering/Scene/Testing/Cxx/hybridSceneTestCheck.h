// CHECK(condition) for the HybridVR::RenderingScene tests: a failed condition is printed with
// its file and line and counted in Failures; main() returns EXIT_FAILURE when Failures > 0.

#ifndef hybridSceneTestCheck_h
#define hybridSceneTestCheck_h

#include <algorithm>
#include <cmath>
#include <iostream>

namespace
{
int Failures = 0;

#define CHECK(cond)                                                                                \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      std::cerr << __FILE__ << ":" << __LINE__ << ": CHECK failed: " #cond << "\n";                \
      ++Failures;                                                                                  \
    }                                                                                              \
  } while (0)

inline bool Near(double a, double b, double tol = 1e-9)
{
  return std::fabs(a - b) <= tol * std::max(1.0, std::fabs(b));
}
} // namespace

#endif
