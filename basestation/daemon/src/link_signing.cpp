#include "ebug/daemon/link_signing.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ebug/firmware/auth_store.h"
#include "ebug/tools/output_file.h"

namespace ebug::basestation::daemon {

namespace {

constexpr uint32_t kStep = firmware::kAuthCounterStep;

}  // namespace

LinkSigning::LinkSigning(const auth::Key& key, std::filesystem::path counter_file)
    : cmac_(key), counter_file_(std::move(counter_file)) {
  if (counter_file_.empty()) return;
  std::error_code error;
  if (std::filesystem::exists(counter_file_, error)) {
    std::ifstream in(counter_file_);
    std::string word;
    uint64_t reserved = 0;
    if (!(in >> word >> reserved) || word != "reserved" || reserved > 0xFFFFFFFFull - 2 * kStep) {
      throw std::runtime_error("counter file " + counter_file_.string() +
                               ": line 1: expected \"reserved N\" with N an integer 0.." +
                               std::to_string(0xFFFFFFFFull - 2 * kStep));
    }
    // Everything up to `reserved` may have been used; the robots may have accepted up to there.
    counter_ = static_cast<uint32_t>(reserved) + kStep;
  }
  reserve(counter_ + kStep);
}

void LinkSigning::reserve(uint32_t up_to) {
  reserved_ = up_to;
  if (counter_file_.empty()) return;
  try {
    tools::write_output_file(counter_file_.string(), "reserved " + std::to_string(reserved_) + "\n");
  } catch (const std::exception& e) {
    throw std::runtime_error("counter file " + counter_file_.string() + ": " + e.what());
  }
}

uint32_t LinkSigning::next_counter() {
  if (counter_ >= 0xFFFFFFFFu - 2 * kStep) {
    throw std::runtime_error("the signing counter is used up: provision a new network key");
  }
  ++counter_;
  if (counter_ >= reserved_) reserve(counter_ + kStep);
  return counter_;
}

void LinkSigning::robot_booted() {
  counter_ += kStep;
  if (counter_ >= reserved_) reserve(counter_ + kStep);
}

}  // namespace ebug::basestation::daemon
