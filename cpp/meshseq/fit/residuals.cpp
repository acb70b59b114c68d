#include "meshseq/fit/residuals.h"

#include <stdexcept>

namespace meshseq {

ErrorType parse_error_type(const std::string& name) {
  if (name == "average") return ErrorType::average;
  if (name == "max") return ErrorType::max;
  if (name == "difference") return ErrorType::difference;
  throw std::invalid_argument("unknown error type '" + name + "' (average, max or difference)");
}

std::string to_string(ErrorType e) {
  switch (e) {
    case ErrorType::average: return "average";
    case ErrorType::max: return "max";
    case ErrorType::difference: return "difference";
  }
  return "max";
}

}  // namespace meshseq
