/* kerf-plot's readers: the first byte picks the G-code reader, the JSON
 * paths reader or the configuration reader (with its validation); the rest
 * is the file.  Each either reads it or fails with a message, never
 * crashes, and a failure leaves no paths. */
#include "plot.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[512];
    kp_error err;
    FILE *f;
    int which, rc;
    if (size < 1) return 0;
    which = data[0] % 3;
    if (!path[0]) {
        const char *dir = getenv("TMPDIR");
        snprintf(path, sizeof path, "%s/kerf-fuzz-plot-%ld", dir && *dir ? dir : "/tmp", (long)getpid());
    }
    f = fopen(path, "wb");
    if (!f) return 0;
    fwrite(data + 1, 1, size - 1, f);
    fclose(f);
    memset(&err, 0, sizeof err);
    if (which < 2) {
        kp_paths p;
        memset(&p, 0, sizeof p);
        rc = which ? kp_read_json(path, 0.01, &p, &err) : kp_read_gcode(path, 0.01, &p, &err);
        if (rc && !err.msg[0]) abort(); /* a failure says why */
        kp_paths_free(&p);
    } else {
        kp_config cfg;
        kp_config_defaults(&cfg);
        rc = kp_config_load(&cfg, path, &err);
        if (!rc) rc = kp_config_validate(&cfg, &err);
        if (rc && !err.msg[0]) abort();
    }
    return 0;
}
