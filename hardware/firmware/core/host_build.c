/* The firmware core as a host library: the twin loads it (twin/core_firmware.py) and the tests
 * drive it. Built with the system C compiler, e.g.
 *     cc -shared -fPIC -O2 -fwrapv -o libmazefw.so host_build.c
 * -fwrapv makes signed overflow wrap, as it does in Interactive C.
 */
#include "protocol.c"
#include "robot_core.c"
#include "motion.c"
#include "align.c"
#include "tick.c"
#include "requests.c"
#include "state_io.c"
