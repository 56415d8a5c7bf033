// Number text that does not depend on the process locale: every number the
// project reads (YAML scalars, CSV cells, CLI options) or writes (CSV, logs'
// headers, messages) goes through std::from_chars / std::to_chars, so a host
// that calls setlocale(LC_ALL, "") or std::locale::global with a comma-decimal
// locale (de_DE.UTF-8) reads and writes the same bytes as the "C" locale.
#pragma once

#include <string>
#include <string_view>

namespace fulcrum {

enum class NumberStatus { Ok, NotANumber, OutOfRange };

// The whole of `text` as a double, in the "C" locale's syntax (an optional
// sign, digits with '.', an optional exponent; "inf", "nan"). OutOfRange: the
// literal overflows or underflows a double (strtod's ERANGE); x is then unset.
NumberStatus parseNumber(std::string_view text, double& x);

// printf's "%.<precision>g" in the "C" locale.
std::string formatGeneral(double x, int precision);
// printf's "%.<decimals>f" in the "C" locale.
std::string formatFixed(double x, int decimals);

}  // namespace fulcrum
