/* Output files written with care (outfile.h) and the CSV writer's whole rows (telemetry.h): what is
 * replaced, what is refused, the temporary file of a recording, and a write cut by the file size
 * limit ending on its last whole row. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "outfile.h"
#include "telemetry.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/rr_test_outfile_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void path_in(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
}

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static void read_file(const char *path, char *buf, size_t n)
{
    FILE *fp = fopen(path, "r");
    assert_non_null(fp);
    size_t got = fread(buf, 1, n - 1, fp);
    buf[got] = '\0';
    fclose(fp);
}

static const OutfileKind csv_kind = {"log", "telemetry CSV", tm_log_is_csv};

static void test_replaces_only_its_own(void **state)
{
    (void)state;
    char p[128], err[512], buf[256];
    path_in(p, sizeof p, "a.csv");
    int fd = outfile_open(p, &csv_kind, false, err, sizeof err); /* a new file */
    assert_true(fd >= 0);
    assert_int_equal(write(fd, "t,theta\n1,2\n", 12), 12);
    close(fd);
    fd = outfile_open(p, &csv_kind, false, err, sizeof err); /* its own CSV: replaced, from empty */
    assert_true(fd >= 0);
    struct stat st;
    assert_int_equal(fstat(fd, &st), 0);
    assert_int_equal(st.st_size, 0);
    close(fd);
    path_in(p, sizeof p, "notes.txt");
    write_file(p, "t,not_a_column\nprecious\n");
    assert_int_equal(outfile_open(p, &csv_kind, false, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a telemetry CSV"));
    read_file(p, buf, sizeof buf);
    assert_string_equal(buf, "t,not_a_column\nprecious\n");
    fd = outfile_open(p, &csv_kind, true, err, sizeof err); /* forced */
    assert_true(fd >= 0);
    close(fd);
    read_file(p, buf, sizeof buf);
    assert_string_equal(buf, "");
    assert_int_equal(outfile_open(dir, &csv_kind, false, err, sizeof err), -1);
    assert_non_null(strstr(err, "directory"));
}

static void test_symlink_refused_unless_forced(void **state)
{
    (void)state;
    char target[128], link[128], err[512], buf[64];
    path_in(target, sizeof target, "victim");
    path_in(link, sizeof link, "link.csv");
    write_file(target, "precious\n");
    assert_int_equal(symlink(target, link), 0);
    assert_int_equal(outfile_open(link, &csv_kind, false, err, sizeof err), -1);
    assert_non_null(strstr(err, "symbolic link"));
    read_file(target, buf, sizeof buf);
    assert_string_equal(buf, "precious\n");
    char dangling[128];
    path_in(dangling, sizeof dangling, "dangling.csv");
    assert_int_equal(symlink("/nonexistent/x", dangling), 0);
    assert_int_equal(outfile_open(dangling, &csv_kind, false, err, sizeof err), -1);
    int fd = outfile_open(link, &csv_kind, true, err, sizeof err);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, "t\n", 2), 2);
    close(fd);
    read_file(target, buf, sizeof buf);
    assert_string_equal(buf, "t\n");
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
}

static bool starts_rec(const char *head, size_t n)
{
    return n >= 4 && memcmp(head, "#rec", 4) == 0;
}

static void test_temp_then_rename(void **state)
{
    (void)state;
    const OutfileKind rec = {"record", "recording", starts_rec};
    char p[128], err[512], buf[64];
    path_in(p, sizeof p, "r.rr");
    write_file(p, "#rec old\n");
    OutfileTemp t;
    int fd = outfile_temp_open(&t, p, &rec, false, err, sizeof err);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, "#rec new\n", 9), 9);
    close(fd);
    read_file(p, buf, sizeof buf);
    assert_string_equal(buf, "#rec old\n"); /* the old content until the end */
    assert_int_equal(outfile_commit(&t, err, sizeof err), 0);
    read_file(p, buf, sizeof buf);
    assert_string_equal(buf, "#rec new\n");
    assert_int_equal(access(t.temp, F_OK), -1);
    path_in(p, sizeof p, "other.rr");
    write_file(p, "echo hand-written\n");
    assert_int_equal(outfile_temp_open(&t, p, &rec, false, err, sizeof err), -1);
    fd = outfile_temp_open(&t, p, &rec, true, err, sizeof err);
    assert_true(fd >= 0);
    close(fd);
    outfile_discard(&t); /* nothing written: the file stays */
    read_file(p, buf, sizeof buf);
    assert_string_equal(buf, "echo hand-written\n");
}

/* "-" is standard input or output elsewhere (`--headless -`): `log -` and `record -` made a file
 * named '-' without a word.  Refused; ./- names that file. */
static void test_dash_is_not_a_file_name(void **state)
{
    (void)state;
    char cwd[PATH_MAX], err[512];
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(dir), 0);
    const OutfileKind rec = {"record", "recording", starts_rec};
    OutfileTemp t;
    int fd1 = outfile_open("-", &csv_kind, false, err, sizeof err);
    bool said1 = fd1 < 0 && strstr(err, "log: '-' is not a file name here") != NULL;
    int fd2 = outfile_temp_open(&t, "-", &rec, true, err, sizeof err);
    bool said2 = fd2 < 0 && strstr(err, "record: '-' is not a file name here") != NULL;
    bool made = access("-", F_OK) == 0;
    int fd3 = outfile_open("./-", &csv_kind, false, err, sizeof err);
    assert_int_equal(chdir(cwd), 0);
    if (fd1 >= 0)
        close(fd1);
    if (fd2 >= 0)
        close(fd2);
    assert_true(said1 && said2 && !made);
    assert_true(fd3 >= 0);
    close(fd3);
}

static void test_same_file(void **state)
{
    (void)state;
    char a[128], b[256];
    path_in(a, sizeof a, "s.csv");
    snprintf(b, sizeof b, "%s/./s.csv", dir);
    assert_true(outfile_same(a, b)); /* neither exists: the same directory and name */
    write_file(a, "x\n");
    assert_true(outfile_same(a, b));
    path_in(b, sizeof b, "t.csv");
    assert_false(outfile_same(a, b));
    assert_int_equal(link(a, b), 0); /* a hard link: the same inode */
    assert_true(outfile_same(a, b));
}

/* Past the file size limit a write fails part way: the file is cut back to its last whole row,
 * the error stays, and no row is written after it. */
static void test_log_ends_on_a_whole_row(void **state)
{
    (void)state;
    char p[128], err[512];
    path_in(p, sizeof p, "big.csv");
    TmLog log = {0};
    assert_int_equal(tm_log_open(&log, p, 0.0, NULL, false, err, sizeof err), 0);
    struct rlimit old, lim;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    lim = old;
    lim.rlim_cur = 100000;
    void (*was)(int) = signal(SIGXFSZ, SIG_IGN);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
    TmSample s;
    for (int i = 0; i < TM_COUNT; i++)
        s.v[i] = 0.123456789 * (i + 1);
    for (int r = 0; r < 3000; r++) {
        s.v[TM_T] = r;
        tm_log_row(&log, &s);
    }
    assert_int_equal(log.error, EFBIG);
    assert_int_equal(tm_log_close(&log), -1);
    setrlimit(RLIMIT_FSIZE, &old);
    signal(SIGXFSZ, was);
    FILE *fp = fopen(p, "r");
    assert_non_null(fp);
    char line[8192];
    long lines = 0, size = 0;
    int fields0 = -1;
    while (fgets(line, sizeof line, fp)) {
        size_t n = strlen(line);
        size += (long)n;
        assert_true(n > 0 && line[n - 1] == '\n'); /* no cut row */
        int fields = 1;
        for (char *c = line; *c; c++)
            fields += *c == ',';
        if (fields0 < 0)
            fields0 = fields;
        assert_int_equal(fields, fields0);
        lines++;
    }
    fclose(fp);
    assert_true(size <= 100000 && size > 100000 - 4 * TM_LOG_ROW_MAX);
    assert_int_equal(size, log.bytes);
    assert_true(lines > 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_replaces_only_its_own, setup, teardown),
        cmocka_unit_test_setup_teardown(test_symlink_refused_unless_forced, setup, teardown),
        cmocka_unit_test_setup_teardown(test_temp_then_rename, setup, teardown),
        cmocka_unit_test_setup_teardown(test_same_file, setup, teardown),
        cmocka_unit_test_setup_teardown(test_dash_is_not_a_file_name, setup, teardown),
        cmocka_unit_test_setup_teardown(test_log_ends_on_a_whole_row, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
