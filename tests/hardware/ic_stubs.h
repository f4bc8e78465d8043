/* Just enough of Interactive C's Handy Board library for gcc to check handyboard.c. */
#define persistent /* IC's globals that a reset keeps: plain globals to gcc */
int servo0;
int servo1;
static int ic_memory[0x1100];
int peek(int address) { return ic_memory[address & 0x10FF]; }
void poke(int address, int value) { ic_memory[address & 0x10FF] = value; }
int analog(int port) { return port & 0xFF; }
int digital(int port) { return port & 0; }
void msleep(long ms) { (void)ms; }
long mseconds(void) { return 0; }
void disable_pcode_serial(void) {}
void init_expbd_servos(int on) { (void)on; }
