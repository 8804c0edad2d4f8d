#pragma once

#include <string>

namespace trigrasp {

// A double as text, for messages and text files. Both read back to the same double.

// 17 significant digits, as printf's "%.17g" (and a stream with precision(17)) writes them:
// "0.10000000000000001", "1e-06", "nan", "-inf".
std::string FormatFull(double x);

// "%.Ng" with the fewest significant digits N (1 .. 17) that reads back to x: "0.1", "1e-06",
// "0.30000000000000004", "nan"; "%g" picks the exponent form when it is shorter for those digits
// ("2e+02" for 200).
std::string FormatShortest(double x);

}  // namespace trigrasp
