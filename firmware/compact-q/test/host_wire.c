/*
 * host_wire.c - cq_wire.c on the host, as a line filter for tests/tests/compact_q_wire.rs:
 *
 *   S <hex payload>   build a frame of the payload with cq_put_u8 / cq_send; prints "T <hex frame>"
 *   R <hex bytes>     feed the bytes to cq_rx_byte; prints one line per result other than MORE:
 *                     "F <hex payload>" for a good frame, "E <result number>" otherwise
 *
 * Built with cc -std=c99 -DCQ_HOST; hal_tx collects the sent bytes.
 */
#include <stdio.h>
#include <string.h>

#include "../cq_wire.h"
#include "../hal.h"

static uint8_t sent[256];
static unsigned sent_len;

void hal_tx(uint8_t b)
{
    if (sent_len < sizeof sent) {
        sent[sent_len++] = b;
    }
}

static int nibble(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

/* Parses hex from s into out (at most cap bytes); returns the count or -1. */
static int unhex(const char *s, uint8_t *out, int cap)
{
    int n = 0;
    while (s[0] != '\0' && s[0] != '\n') {
        int hi = nibble(s[0]);
        int lo = nibble(s[1]);
        if (hi < 0 || lo < 0 || n >= cap) {
            return -1;
        }
        out[n++] = (uint8_t)(hi * 16 + lo);
        s += 2;
    }
    return n;
}

int main(void)
{
    static char line[4096];
    static uint8_t bytes[2048];
    cq_wire_init();
    while (fgets(line, sizeof line, stdin) != NULL) {
        int n;
        int i;
        if (strlen(line) < 2 || line[1] != ' ') {
            return 2;
        }
        n = unhex(line + 2, bytes, (int)sizeof bytes);
        if (n < 0) {
            return 3;
        }
        if (line[0] == 'S') {
            cq_tx_len = 0;
            for (i = 0; i < n; i++) {
                cq_put_u8(bytes[i]);
            }
            sent_len = 0;
            cq_send();
            printf("T ");
            for (i = 0; i < (int)sent_len; i++) {
                printf("%02x", sent[i]);
            }
            printf("\n");
        } else if (line[0] == 'R') {
            for (i = 0; i < n; i++) {
                uint8_t r = cq_rx_byte(bytes[i]);
                if (r == CQ_RX_FRAME) {
                    int k;
                    printf("F ");
                    for (k = 0; k < cq_rx_len; k++) {
                        printf("%02x", cq_buf[k]);
                    }
                    printf("\n");
                } else if (r != CQ_RX_MORE) {
                    printf("E %u\n", (unsigned)r);
                }
            }
        } else {
            return 4;
        }
        fflush(stdout);
    }
    return 0;
}
