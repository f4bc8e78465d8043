/* gcc -fsyntax-only check of the whole firmware against the Interactive C stubs. */
#include "ic_stubs.h"
#include "protocol.c"
#define main firmware_main
#include "maze_robot.c"
