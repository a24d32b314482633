#include "demo/joystick_source.h"

namespace fuselab {

// Out of line so that the vtable lives in one translation unit.
JoystickSource::~JoystickSource() = default;

}  // namespace fuselab
