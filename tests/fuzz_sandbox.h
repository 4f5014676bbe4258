/* The fuzz targets' sandbox: a fresh directory under $TMPDIR (or /tmp) that is the working
 * directory, emptied and seeded with the same few files before each input, so `log`, `play` and
 * `config` run on real files and every input starts alike. */
#ifndef RR_FUZZ_SANDBOX_H
#define RR_FUZZ_SANDBOX_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Files every input finds: a macro that plays another, a config, a CSV. */
static const char *const fuzz_seed_files[][2] = {
    {"a.rr", "model analytic\nset zeta 0.3\ntorque 1 for 0.1\nrun 0.05\necho a {theta}\n"},
    {"b.rr", "macro twice\n  play a.rr\n  play a.rr\nend\ntwice\n"},
    {"c.ini", "[robot]\npreset = adams\nzeta = 0.5 ; comment\n[sim]\ndt = 2e-3\nvariant = thesis\n"},
    {"d.csv", "t,theta\n0,0\n"},
};

static char fuzz_sandbox_dir[256];

static void fuzz_sandbox_empty(void)
{
    DIR *d = opendir(".");
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            unlink(e->d_name);
    closedir(d);
}

static void fuzz_sandbox_leave(void)
{
    fuzz_sandbox_empty();
    rmdir(fuzz_sandbox_dir);
}

static void fuzz_sandbox_enter(void)
{
    char *dir = fuzz_sandbox_dir;
    if (dir[0])
        return;
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, sizeof fuzz_sandbox_dir, "%s/rr_fuzz_XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir) || chdir(dir) != 0) {
        perror("fuzz sandbox");
        abort();
    }
    atexit(fuzz_sandbox_leave);
}

/* Empties the working directory (the sandbox) and writes the seed files again. */
static void fuzz_sandbox_reset(void)
{
    fuzz_sandbox_enter();
    fuzz_sandbox_empty();
    for (size_t i = 0; i < sizeof fuzz_seed_files / sizeof fuzz_seed_files[0]; i++) {
        FILE *fp = fopen(fuzz_seed_files[i][0], "w");
        if (fp) {
            fputs(fuzz_seed_files[i][1], fp);
            fclose(fp);
        }
    }
}

#endif
