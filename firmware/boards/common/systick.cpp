// The SysTick exception of systick.hpp: one more wrap of the 24-bit counter. Replaces the startup's weak handler
// in the images that link this file.
#include "common/systick.hpp"

extern "C" void SysTick_Handler() { glint::board::systick::wraps = glint::board::systick::wraps + 1; }
