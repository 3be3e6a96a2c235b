// ebug-eeprom: writes and reads the eBug's settings EEPROM image (robot id, wheel geometry,
// stepper limits, timeouts and the core's parameters) as Intel HEX for avrdude.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ebug/auth/nettle_cipher.h"
#include "ebug/core/params.h"
#include "ebug/firmware/auth_store.h"
#include "ebug/firmware/intel_hex.h"
#include "ebug/firmware/settings.h"
#include "ebug/firmware/settings_store.h"
#include "ebug/tools/command_line.h"
#include "ebug/tools/input_file.h"
#include "ebug/tools/number_option.h"
#include "ebug/tools/output_file.h"
#include "ebug/tools/standard_streams.h"

namespace {

using ebug::core::ParamId;
using ebug::core::Status;
using ebug::firmware::FirmwareParamId;
using ebug::firmware::Settings;

constexpr int kExitMakeFailed = 1;
constexpr int kExitNotValid = 2;  // show: unreadable or not a loadable image; the robot would use defaults
static_assert(kExitNotValid == ebug::tools::kExitUsage, "--help documents one status for both");

// Applies "name=value"; returns an error message, empty on success.
std::string apply_assignment(Settings* settings, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) return "expected NAME=VALUE";
  const std::string name = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  FirmwareParamId firmware_id;
  ParamId core_id;
  const bool is_firmware = ebug::firmware::firmware_param_find(name.c_str(), &firmware_id) == Status::kOk;
  if (!is_firmware && ebug::core::param_find(name.c_str(), &core_id) != Status::kOk) {
    return "no setting named '" + name + "' (ebug-eeprom show lists them)";
  }
  const ebug::core::ParamInfo info =
      is_firmware ? ebug::firmware::firmware_param_info(firmware_id) : ebug::core::param_info(core_id);
  const ebug::tools::NumberRange range = ebug::tools::range_of(info.min_value, info.max_value);
  const std::string problem = ebug::tools::check_number_text(text, range);
  if (!problem.empty()) return problem;
  const float value = std::stof(text);  // checked above: a finite number in range
  const Status status = is_firmware
                            ? ebug::firmware::firmware_param_set(&settings->firmware, firmware_id, value)
                            : ebug::core::param_set(&settings->core, core_id, value);
  // In range, so the only remaining refusal is a fraction where the setting counts something.
  if (status != Status::kOk)
    return "must be a whole number in " + ebug::tools::describe(range) + ", got '" + text + "'";
  return "";
}

// An EEPROM image in Intel HEX: 2 KiB of data is some 6 KiB of text; 1 MiB is plenty.
constexpr size_t kMaxImageFileBytes = size_t{1} << 20;

void print_settings(const Settings& s) {
  for (uint8_t i = 0; i < static_cast<uint8_t>(FirmwareParamId::kCount); ++i) {
    float value = 0.0f;
    ebug::firmware::firmware_param_get(s.firmware, static_cast<FirmwareParamId>(i), &value);
    std::printf("%s = %g\n", ebug::firmware::firmware_param_info(static_cast<FirmwareParamId>(i)).name,
                value);
  }
  for (uint8_t i = 0; i < static_cast<uint8_t>(ParamId::kCount); ++i) {
    float value = 0.0f;
    ebug::core::param_get(s.core, static_cast<ParamId>(i), &value);
    std::printf("%s = %g\n", ebug::core::param_info(static_cast<ParamId>(i)).name, value);
  }
}

int run_make(const std::vector<std::string>& assignments, const std::string& output,
             const std::string& key_file) {
  Settings settings = ebug::firmware::default_settings();
  for (const std::string& a : assignments) {
    const std::string error = apply_assignment(&settings, a);
    if (!error.empty()) {
      std::cerr << "ebug-eeprom: --set " << a << ": " << error << "\n";
      return kExitMakeFailed;
    }
  }
  if (ebug::firmware::settings_validate(settings) != Status::kOk) {
    std::cerr << "ebug-eeprom: the settings contradict each other (needs min_step_hz <= max_step_hz, "
                 "r_stop_mm < r_wf_mm < r_avoid_mm <= r_scan_mm, omega_min_rad_s <= omega_max_rad_s)\n";
    return kExitMakeFailed;
  }
  std::vector<uint8_t> image(ebug::firmware::kSettingsImageMax);
  uint16_t length = ebug::firmware::settings_image_encode(settings, image.data());
  if (!key_file.empty()) {
    // The key block after the settings (erased bytes between): signing on with the network key.
    ebug::firmware::AuthSettings auth{};
    try {
      const ebug::auth::Key key = ebug::auth::read_key_file(key_file);
      std::copy(key.begin(), key.end(), auth.key);
    } catch (const std::runtime_error& e) {
      std::cerr << "ebug-eeprom: --key-file: " << e.what() << "\n";
      return kExitMakeFailed;
    }
    auth.flags = ebug::firmware::kAuthSigning;
    image.resize(ebug::firmware::kAuthKeyAddress + ebug::firmware::kAuthKeyImageSize, 0xFF);
    std::fill(image.begin() + length, image.begin() + ebug::firmware::kAuthKeyAddress, 0xFF);
    ebug::firmware::auth_key_image_encode(auth, image.data() + ebug::firmware::kAuthKeyAddress);
    std::fill(std::begin(auth.key), std::end(auth.key), 0);
    length = static_cast<uint16_t>(image.size());
  }
  try {
    ebug::tools::write_output_file(output, ebug::firmware::intel_hex_encode({image.data(), length}));
  } catch (const ebug::tools::OutputError& e) {
    std::cerr << "ebug-eeprom: " << e.what() << "\n";
    return kExitMakeFailed;
  }
  std::printf("wrote %s: %u bytes of settings for robot %u%s\n", output.c_str(), unsigned{length},
              unsigned{settings.firmware.robot_id},
              key_file.empty() ? "" : ", radio signing on (key not shown)");
  std::printf("write it with: avrdude -p x128a1 -c atmelice_pdi -P usb -U eeprom:w:%s:i\n", output.c_str());
  return 0;
}

int run_show(const std::string& input) {
  std::string text;
  try {
    text = ebug::tools::read_input_file(input, "EEPROM image", kMaxImageFileBytes);
  } catch (const ebug::tools::InputError& e) {
    std::cerr << "ebug-eeprom: " << e.what() << "\n";
    return kExitNotValid;
  }
  const ebug::firmware::IntelHexResult hex = ebug::firmware::intel_hex_decode(text);
  if (!hex.ok) {
    std::cerr << "ebug-eeprom: " << input << ": " << hex.error << "\n";
    return kExitNotValid;
  }
  Settings settings;
  const auto load = ebug::firmware::settings_image_decode(
      hex.bytes.data(), static_cast<uint16_t>(std::min<std::size_t>(hex.bytes.size(), 0xFFFF)), &settings);
  std::printf("%s: %s\n", input.c_str(), ebug::firmware::settings_load_name(load));
  if (load != ebug::firmware::SettingsLoad::kLoaded) {
    std::printf("the robot would run on default settings:\n");
  }
  print_settings(settings);
  // The key block, if the image reaches it; the key itself is never printed.
  ebug::firmware::AuthSettings auth{};
  const bool has_block =
      hex.bytes.size() >= ebug::firmware::kAuthKeyAddress + ebug::firmware::kAuthKeyImageSize;
  const auto auth_load =
      has_block ? ebug::firmware::auth_key_image_decode(hex.bytes.data() + ebug::firmware::kAuthKeyAddress,
                                                        ebug::firmware::kAuthKeyImageSize, &auth)
                : ebug::firmware::AuthLoad::kBlank;
  std::fill(std::begin(auth.key), std::end(auth.key), 0);
  if (auth_load == ebug::firmware::AuthLoad::kCorrupt) {
    std::printf("radio signing: key block corrupt (the robot would refuse every signed command)\n");
    return kExitNotValid;
  }
  std::printf("radio signing: %s\n",
              auth_load == ebug::firmware::AuthLoad::kLoaded && (auth.flags & ebug::firmware::kAuthSigning)
                  ? "on (key set, not shown)"
                  : "off");
  return load == ebug::firmware::SettingsLoad::kLoaded ? 0 : kExitNotValid;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes and reads the eBug settings EEPROM image (Intel HEX, for avrdude -U eeprom:...:i)."};
  app.footer(
      "Exit status: 0 done; 1 make: a setting is refused or the file cannot be written (nothing is\n"
      "left behind), or standard output cannot be written; 2 show: the file cannot be read or is not a\n"
      "valid image, or the command line is wrong.");
  app.require_subcommand(1);

  std::vector<std::string> assignments;
  std::string output;
  CLI::App* make = app.add_subcommand("make", "Write an image: the default settings with the given changes");
  make->add_option("--set", assignments,
                   "NAME=VALUE, e.g. robot_id=3 or wheel_diameter_mm=41.5 (repeatable)");
  make->add_option("-o,--output", output, "Intel HEX file to write")->required();
  std::string key_file;
  make->add_option("--key-file", key_file,
                   "turn radio signing on with the AES-128 network key in FILE (32 hex digits, mode 600; the "
                   "base station's key file); the key goes into the image's key block and is never printed");

  std::string input;
  CLI::App* show = app.add_subcommand(
      "show",
      "Decode an image (e.g. read back with avrdude -U eeprom:r:dump.eep:i); exit 2 unless it is valid");
  show->add_option("file", input, "Intel HEX file to read")->required();

  if (const std::optional<int> status = ebug::tools::parse_command_line(app, argc, argv)) return *status;
  const int status = *make ? run_make(assignments, output, key_file) : run_show(input);
  try {
    ebug::tools::flush_standard_output();  // show's settings, or make's "wrote", must not vanish
  } catch (const ebug::tools::OutputError& e) {
    std::cerr << "ebug-eeprom: " << e.what() << "\n";
    return kExitMakeFailed;
  }
  return status;
}
