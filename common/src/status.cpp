#include "ebug/core/status.h"

namespace ebug {
namespace core {

const char* status_name(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kOverflow:
      return "capacity exceeded";
    case Status::kInvalidArgument:
      return "invalid argument";
    case Status::kNotFound:
      return "not found";
    case Status::kNotReady:
      return "not ready";
  }
  return "unknown status";
}

}  // namespace core
}  // namespace ebug
