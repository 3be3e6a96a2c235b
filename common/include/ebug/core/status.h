// Result codes of the core: every capacity overflow and bad argument is reported, never silent.
#ifndef EBUG_CORE_STATUS_H
#define EBUG_CORE_STATUS_H

#include <stdint.h>

namespace ebug {
namespace core {

enum class Status : uint8_t {
  kOk = 0,
  kOverflow,         // a fixed capacity (robots, objects, FPs, messages) was exceeded; the excess was dropped
  kInvalidArgument,  // a parameter or input is out of its documented range
  kNotFound,         // an id, shape or FP that the state does not hold
  kNotReady,         // the operation needs state that is not there yet (e.g. no FP assigned)
};

const char* status_name(Status status);

}  // namespace core
}  // namespace ebug

#endif
