// The firmware a replay runs: anything that boots on a Hal and is then polled once per simulated
// millisecond, as firmware/include/ebug/firmware/app.h prescribes for the eBug application.
#ifndef EBUG_HIL_FIRMWARE_UNDER_TEST_H
#define EBUG_HIL_FIRMWARE_UNDER_TEST_H

#include "ebug/firmware/hal.h"

namespace ebug::hil {

class FirmwareUnderTest {
 public:
  virtual ~FirmwareUnderTest() = default;
  virtual void boot(const firmware::Hal& hal) = 0;  // the Hal outlives the firmware's use of it
  virtual void poll() = 0;
};

}  // namespace ebug::hil

#endif
