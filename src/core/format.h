#pragma once
/// \file Number formatting and parsing that round-trips exactly.
#include <string>
#include <string_view>

namespace fuselab {

/// Shortest decimal text that reads back to exactly the same double ("1.5", "0.1", "-3e-05").
std::string format_double(double v);
/// v with exactly `digits` digits after the point, rounded as printf's "%.*f" (for reports: "3.14", "1000").
std::string format_fixed(double v, int digits);
/// Appends format_double(v) to out (no allocation beyond the string's growth).
void append_double(std::string& out, double v);
/// Parses a whole string as a finite double; returns false on any trailing text, NaN or Inf.
bool parse_double(std::string_view text, double& out);
/// Parses a whole string as a double, accepting "nan"/"inf" spellings (for recordings checks).
bool parse_double_any(std::string_view text, double& out);
/// Parses a whole string as a (possibly signed) 64-bit integer.
bool parse_int(std::string_view text, long long& out);

}  // namespace fuselab
