/* The robot command protocol for the Handy Board (Interactive C) and for gcc.
 *
 * Frames, CRC-16/CCITT-FALSE, an incremental parser with rescans, and single-erasure repair,
 * byte for byte what mazelab/link/frames.py and parser.py do (see docs/protocol.md).
 *
 * Written in the subset of C that Interactive C and gcc both accept: int only (16 bits in
 * IC, so every value is masked to 16 or 8 bits), global arrays, no structs, no pointers, no
 * unsigned types, comments in this style, constants by #define.
 */

#define PREAMBLE 0x55
#define SYNC 0xA7
#define MIN_LEN 3
#define MAX_LEN 19
#define MAX_PAYLOAD 16
#define MAX_FRAME 24
#define FLAG_ACK 1
#define FLAG_RETRY 2
#define QUEUE_SIZE 64

int crc_table[256];
int crc_low_to_high[256];

/* The frame last completed by the parser. */
int frame_flags;
int frame_seq;
int frame_type;
int frame_len;
int frame_payload[MAX_PAYLOAD];

/* Parser state: the frame being collected, bytes waiting to be scanned, the recent burst. */
int rx_buf[MAX_FRAME];
int rx_count;
int rx_need;
int queue[QUEUE_SIZE];
int queue_head;
int queue_count;
int residue[MAX_FRAME];
int residue_count;
int stat_frames;
int stat_crc_errors;
int stat_length_errors;
int stat_repaired;

int work[MAX_FRAME + 1];

void crc_init()
{
    int byte;
    int crc;
    int bit;
    for (byte = 0; byte < 256; byte++) {
        crc = (byte << 8) & 0xFFFF;
        for (bit = 0; bit < 8; bit++) {
            if (crc & 0x8000) {
                crc = ((crc << 1) ^ 0x1021) & 0xFFFF;
            } else {
                crc = (crc << 1) & 0xFFFF;
            }
        }
        crc_table[byte] = crc;
        crc_low_to_high[crc & 0xFF] = byte;
    }
}

int crc_step(int crc, int b)
{
    return (((crc << 8) & 0xFFFF) ^ crc_table[((crc >> 8) ^ b) & 0xFF]) & 0xFFFF;
}

int crc_range(int buf[], int start, int count)
{
    int crc;
    int i;
    crc = 0xFFFF;
    for (i = 0; i < count; i++) {
        crc = crc_step(crc, buf[start + i]);
    }
    return crc;
}

/* Encode a frame into out[]; returns its length. */
int encode_frame(int out[], int flags, int seq, int type, int payload[], int n)
{
    int i;
    int crc;
    out[0] = PREAMBLE;
    out[1] = SYNC;
    out[2] = MIN_LEN + n;
    out[3] = flags & 0xFF;
    out[4] = seq & 0xFF;
    out[5] = type & 0xFF;
    for (i = 0; i < n; i++) {
        out[6 + i] = payload[i] & 0xFF;
    }
    crc = crc_range(out, 2, 4 + n);
    out[6 + n] = (crc >> 8) & 0xFF;
    out[7 + n] = crc & 0xFF;
    return 8 + n;
}

void parser_reset()
{
    rx_count = 0;
    rx_need = 0;
    queue_head = 0;
    queue_count = 0;
    residue_count = 0;
}

void parser_init()
{
    crc_init();
    parser_reset();
    stat_frames = 0;
    stat_crc_errors = 0;
    stat_length_errors = 0;
    stat_repaired = 0;
}

/* Queue a received byte (it also joins the burst kept for repair). */
void parser_put(int b)
{
    int i;
    if (queue_count < QUEUE_SIZE) {
        queue[(queue_head + queue_count) % QUEUE_SIZE] = b & 0xFF;
        queue_count++;
    }
    if (residue_count == MAX_FRAME) {
        for (i = 1; i < MAX_FRAME; i++) {
            residue[i - 1] = residue[i];
        }
        residue_count--;
    }
    residue[residue_count] = b & 0xFF;
    residue_count++;
}

void push_front(int b)
{
    if (queue_count < QUEUE_SIZE) {
        queue_head = (queue_head + QUEUE_SIZE - 1) % QUEUE_SIZE;
        queue[queue_head] = b;
        queue_count++;
    }
}

void accept_buffer(int buf[])
{
    int i;
    frame_flags = buf[3];
    frame_seq = buf[4];
    frame_type = buf[5];
    frame_len = buf[2] - MIN_LEN;
    for (i = 0; i < frame_len; i++) {
        frame_payload[i] = buf[6 + i];
    }
    stat_frames++;
    residue_count = 0;
}

/* Scan one byte; returns 1 when a frame is complete (then in frame_*). */
int parser_step(int b)
{
    int i;
    int crc;
    if (rx_count == 0) {
        if (b == PREAMBLE) {
            rx_buf[0] = b;
            rx_count = 1;
        }
        return 0;
    }
    if (rx_count == 1) {
        if (b == SYNC) {
            rx_buf[1] = b;
            rx_count = 2;
        } else if (b != PREAMBLE) {
            rx_count = 0;
        }
        return 0;
    }
    if (rx_count == 2) {
        if (b >= MIN_LEN && b <= MAX_LEN) {
            rx_buf[2] = b;
            rx_count = 3;
            rx_need = b + 5;
        } else {
            stat_length_errors++;
            rx_count = 0;
            push_front(b);
        }
        return 0;
    }
    rx_buf[rx_count] = b;
    rx_count++;
    if (rx_count < rx_need) {
        return 0;
    }
    rx_count = 0;
    crc = crc_range(rx_buf, 2, rx_need - 4);
    if (crc != ((rx_buf[rx_need - 2] << 8) | rx_buf[rx_need - 1])) {
        stat_crc_errors++;
        for (i = rx_need - 1; i >= 1; i--) {
            push_front(rx_buf[i]);
        }
        return 0;
    }
    accept_buffer(rx_buf);
    return 1;
}

/* Scan queued bytes until a frame completes (returns 1) or the queue is empty (0). */
int parser_next()
{
    int b;
    while (queue_count > 0) {
        b = queue[queue_head];
        queue_head = (queue_head + 1) % QUEUE_SIZE;
        queue_count--;
        if (parser_step(b)) {
            return 1;
        }
    }
    return 0;
}

/* Undo one CRC step over a zero byte. */
int retreat_zero(int state)
{
    int high;
    int low;
    high = crc_low_to_high[state & 0xFF];
    low = ((state ^ crc_table[high]) >> 8) & 0xFF;
    return ((high << 8) | low) & 0xFFFF;
}

int work_valid(int size)
{
    int crc;
    if (work[0] != PREAMBLE || work[1] != SYNC) {
        return 0;
    }
    if (work[2] < MIN_LEN || work[2] > MAX_LEN || work[2] + 5 != size) {
        return 0;
    }
    crc = crc_range(work, 2, size - 4);
    return crc == ((work[size - 2] << 8) | work[size - 1]);
}

/* Requests a robot expects: flags 0 or RETRY, a known type with its exact payload. */
int plausible_request(int size)
{
    int n;
    int type;
    if (work[3] != 0 && work[3] != FLAG_RETRY) {
        return 0;
    }
    n = size - 8;
    type = work[5];
    if (type == 1) {
        return n == 1 && work[6] == 1;
    }
    if (type == 3) {
        return n == 2 && work[6] <= 3;
    }
    if (type == 6) {
        return n == 1 && (work[6] <= 60 || work[6] >= 196);   /* a trim within +-60 */
    }
    if (type == 7) {
        return n == 1;   /* ALIGN: a command id */
    }
    return (type == 2 || type == 4 || type == 5) && n == 0;
}

/* Fill work[] with burst[start..] and the missing byte at position k; 1 if it checks out. */
int try_erasure(int start, int count, int k)
{
    int size;
    int body;
    int i;
    int crc;
    int state;
    int target;
    size = count + 1;
    body = size - 4;
    for (i = 0; i < k; i++) {
        work[i] = residue[start + i];
    }
    work[k] = 0;
    for (i = k; i < count; i++) {
        work[i + 1] = residue[start + i];
    }
    if (k == 0) {
        work[0] = PREAMBLE;
    } else if (k == 1) {
        work[1] = SYNC;
    } else if (k == 2) {
        work[2] = body - 1;
    } else if (k < 2 + body) {
        target = (work[size - 2] << 8) | work[size - 1];
        state = crc_range(work, 2, body) ^ target;
        for (i = 0; i < body - (k - 2) - 1; i++) {
            state = retreat_zero(state);
        }
        for (i = 0; i < 256; i++) {
            if (crc_table[i] == state) {
                break;
            }
        }
        if (i == 256) {
            return 0;
        }
        work[k] = i;
    } else {
        crc = crc_range(work, 2, body);
        if (k == size - 2 && (crc & 0xFF) != residue[start + count - 1]) {
            return 0;
        }
        if (k == size - 1 && ((crc >> 8) & 0xFF) != residue[start + count - 1]) {
            return 0;
        }
        work[size - 2] = (crc >> 8) & 0xFF;
        work[size - 1] = crc & 0xFF;
    }
    return work_valid(size) && plausible_request(size);
}

int repaired_frame[MAX_FRAME];
int repaired_size;

/* The line went quiet: repair a burst one byte short of a request. Returns 1 if repaired. */
int parser_flush()
{
    int size;
    int start;
    int k;
    int i;
    int found;
    int same;
    found = 0;
    for (size = 8; size <= MAX_FRAME; size++) {
        start = residue_count - size + 1;
        if (start < 0 || (residue[start] != PREAMBLE && residue[start] != SYNC)) {
            continue;
        }
        for (k = 0; k < size; k++) {
            if (!try_erasure(start, size - 1, k)) {
                continue;
            }
            if (found == 0) {
                for (i = 0; i < size; i++) {
                    repaired_frame[i] = work[i];
                }
                repaired_size = size;
                found = 1;
            } else {
                same = (size == repaired_size);
                for (i = 0; same && i < size; i++) {
                    same = (repaired_frame[i] == work[i]);
                }
                if (!same) {
                    found = 2;
                }
            }
        }
    }
    rx_count = 0;
    residue_count = 0;
    if (found != 1) {
        return 0;
    }
    stat_repaired++;
    accept_buffer(repaired_frame);
    return 1;
}
