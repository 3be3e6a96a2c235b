// The eBug application (firmware/) as the firmware under test of a replay.
#ifndef EBUG_HIL_EBUG_FIRMWARE_H
#define EBUG_HIL_EBUG_FIRMWARE_H

#include <memory>

#include "ebug/firmware/app.h"
#include "ebug/hil/firmware_under_test.h"

namespace ebug::hil {

class EbugFirmware : public FirmwareUnderTest {
 public:
  EbugFirmware();
  void boot(const firmware::Hal& hal) override { firmware::app_init(app_.get(), &hal); }
  void poll() override { firmware::app_poll(app_.get()); }
  const firmware::App& app() const { return *app_; }

 private:
  std::unique_ptr<firmware::App> app_;  // a few KiB: on the heap, not the caller's stack
};

}  // namespace ebug::hil

#endif
