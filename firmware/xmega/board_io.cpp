#include <avr/eeprom.h>
#include <avr/io.h>
#include <avr/wdt.h>

#include "board_parts.h"
#include "pin_map.h"

namespace ebug {
namespace firmware {
namespace xmega {

namespace {

int16_t g_temperature_centi_degc = 0;
uint16_t g_battery_mv = 0;

uint32_t adc_to_uv(int16_t raw) {
  const uint32_t positive = raw < 0 ? 0u : static_cast<uint32_t>(raw);
  return positive * pins::kAdcReferenceUv / pins::kAdcFullScale;
}

// Channel 0 reads the temperature, channel 1 the battery; a conversion that has finished is
// taken and the next one started, so a reading never waits for the ADC.
void adc_refresh() {
  if (EBUG_ADC.CH0.INTFLAGS & ADC_CH_CHIF_bm) {
    EBUG_ADC.CH0.INTFLAGS = ADC_CH_CHIF_bm;
    // LM35: 10 mV per degC, so centi-degC = uV / 100.
    g_temperature_centi_degc = static_cast<int16_t>(adc_to_uv(static_cast<int16_t>(EBUG_ADC.CH0.RES)) / 100u);
    EBUG_ADC.CH0.CTRL |= ADC_CH_START_bm;
  }
  if (EBUG_ADC.CH1.INTFLAGS & ADC_CH_CHIF_bm) {
    EBUG_ADC.CH1.INTFLAGS = ADC_CH_CHIF_bm;
    g_battery_mv = static_cast<uint16_t>(adc_to_uv(static_cast<int16_t>(EBUG_ADC.CH1.RES)) *
                                         pins::kBatteryDividerRatio / 1000u);
    EBUG_ADC.CH1.CTRL |= ADC_CH_START_bm;
  }
}

}  // namespace

void io_init() {
  EBUG_LED_PORT.OUTCLR = pins::kLedPins;
  EBUG_LED_PORT.DIRSET = pins::kLedPins;
  EBUG_LED_TIMER.PER = 255;
  EBUG_LED_TIMER.CCA = 0;
  EBUG_LED_TIMER.CCB = 0;
  EBUG_LED_TIMER.CCC = 0;
  EBUG_LED_TIMER.CTRLB = TC_WGMODE_SS_gc | TC0_CCAEN_bm | TC0_CCBEN_bm | TC0_CCCEN_bm;
  EBUG_LED_TIMER.CTRLA = TC_CLKSEL_DIV64_gc;  // ~2 kHz PWM: no visible flicker

  EBUG_ADC_PORT.DIRCLR = PIN1_bm | PIN2_bm;
  EBUG_ADC.CTRLB = ADC_CONMODE_bm | ADC_RESOLUTION_12BIT_gc;  // signed: no unsigned-mode offset
  EBUG_ADC.REFCTRL = ADC_REFSEL_VCC_gc;
  EBUG_ADC.PRESCALER = ADC_PRESCALER_DIV256_gc;  // 125 kHz ADC clock, within the 2 MHz limit
  EBUG_ADC.CH0.CTRL = ADC_CH_INPUTMODE_SINGLEENDED_gc;
  EBUG_ADC.CH0.MUXCTRL = pins::kTemperatureMuxpos;
  EBUG_ADC.CH1.CTRL = ADC_CH_INPUTMODE_SINGLEENDED_gc;
  EBUG_ADC.CH1.MUXCTRL = pins::kBatteryMuxpos;
  EBUG_ADC.CTRLA = ADC_ENABLE_bm;
  EBUG_ADC.CH0.CTRL |= ADC_CH_START_bm;
  EBUG_ADC.CH1.CTRL |= ADC_CH_START_bm;

  wdt_enable(EBUG_WATCHDOG_PERIOD);
}

void led_set(uint8_t red, uint8_t green, uint8_t blue) {
  EBUG_LED_TIMER.CCABUF = red;
  EBUG_LED_TIMER.CCBBUF = green;
  EBUG_LED_TIMER.CCCBUF = blue;
}

int16_t temperature_centi_degc() {
  adc_refresh();
  return g_temperature_centi_degc;
}

uint16_t battery_mv() {
  adc_refresh();
  return g_battery_mv;
}

bool eeprom_read(uint16_t address, uint8_t* data, uint16_t length) {
  if (static_cast<uint32_t>(address) + length > EEPROM_SIZE) return false;
  eeprom_read_block(data, reinterpret_cast<const void*>(address), length);
  return true;
}

bool eeprom_write(uint16_t address, const uint8_t* data, uint16_t length) {
  if (static_cast<uint32_t>(address) + length > EEPROM_SIZE) return false;
  // update: bytes that already hold the value are not rewritten (EEPROM wear).
  eeprom_update_block(data, reinterpret_cast<void*>(address), length);
  for (uint16_t i = 0; i < length; ++i) {
    wdt_reset();  // a page write takes a few ms; long blocks must not trip the watchdog
    if (eeprom_read_byte(reinterpret_cast<const uint8_t*>(address + i)) != data[i]) return false;
  }
  return true;
}

void watchdog_kick() {
  wdt_reset();
}

}  // namespace xmega
}  // namespace firmware
}  // namespace ebug
