/* Test harness: runs hardware/firmware/core/protocol.c (compiled with gcc) on commands from stdin.
 *   feed <hex>          queue bytes, print every frame they complete
 *   flush               try a single-erasure repair of the last burst
 *   encode F S T <hex>  print the encoded frame ("-" for no payload)
 *   crc <hex>           print the CRC-16 of the bytes
 */
#include <stdio.h>
#include <string.h>

#include "protocol.c"

static int parse_hex(const char *text, int out[], int max)
{
    int n = 0;
    unsigned int value;
    while (n < max && sscanf(text, "%2x", &value) == 1) {
        out[n++] = (int)value;
        text += 2;
        while (*text == ' ') {
            text++;
        }
    }
    return n;
}

static void print_frame(void)
{
    int i;
    printf("frame %02x %02x %02x ", frame_flags, frame_seq, frame_type);
    if (frame_len == 0) {
        printf("-");
    }
    for (i = 0; i < frame_len; i++) {
        printf("%02x", frame_payload[i]);
    }
    printf("\n");
}

int main(void)
{
    char line[4096];
    int bytes[2048];
    int out[MAX_FRAME];
    int n, i, flags, seq, type;
    char payload[256];
    parser_init();
    while (fgets(line, sizeof line, stdin) != NULL) {
        line[strcspn(line, "\n")] = 0;
        if (strncmp(line, "feed ", 5) == 0) {
            n = parse_hex(line + 5, bytes, 2048);
            for (i = 0; i < n; i++) {
                parser_put(bytes[i]);
                while (parser_next()) {
                    print_frame();
                }
            }
            printf("end\n");
        } else if (strcmp(line, "flush") == 0) {
            if (parser_flush()) {
                print_frame();
            }
            printf("end\n");
        } else if (sscanf(line, "encode %x %x %x %255s", (unsigned int *)&flags, (unsigned int *)&seq,
                          (unsigned int *)&type, payload) == 4) {
            n = strcmp(payload, "-") == 0 ? 0 : parse_hex(payload, bytes, MAX_PAYLOAD);
            n = encode_frame(out, flags, seq, type, bytes, n);
            for (i = 0; i < n; i++) {
                printf("%02x", out[i]);
            }
            printf("\n");
        } else if (strncmp(line, "crc ", 4) == 0) {
            n = parse_hex(line + 4, bytes, 2048);
            printf("%04x\n", crc_range(bytes, 0, n));
        }
        fflush(stdout);
    }
    return 0;
}
