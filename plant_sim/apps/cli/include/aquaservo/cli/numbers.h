// Strict number parsing for flag values, and the shortest text of a number.
// Accepted: plain decimal, optional leading '-', digits with an optional
// fraction and exponent ("2500", "-0.5", ".5", "1e-6"). Refused: leading or
// trailing blanks, '+', hex, inf/nan, and anything else strtod would take.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace aquaservo::cli {

/// The finite double written in text, or nothing if text is not a plain
/// decimal number or is out of double's range.
std::optional<double> decimal(const std::string& text);

/// The integer written in text (optional '-', then digits only), or nothing
/// if text is not one or does not fit in 64 bits.
std::optional<std::int64_t> decimal_int(const std::string& text);

/// The unsigned integer written in text (digits only), or nothing.
std::optional<std::uint64_t> decimal_uint(const std::string& text);

/// Shortest text of v in its own type (std::to_chars): a value exactly
/// representable as a float (a firmware float widened) as the float's
/// shortest text, read back as float it is exactly v ("0.01" for 0.01f);
/// any other double as the shortest text that reads back as exactly v
/// ("0.003"). The numbers the tools print go through here (issue 17),
/// but for parameter-file keys (shortest_double()).
std::string shortest(double v);

/// Shortest text that reads back as exactly the double v, even when v is
/// also exactly a float: for a value stored and read back as a double (a
/// parameter file's key), where shortest() could give the float's text.
std::string shortest_double(double v);

/// Shortest text that reads back as exactly the float v, e.g. "0.28".
std::string shortest(float v);

}  // namespace aquaservo::cli
