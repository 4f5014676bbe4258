/* Headless runs: a macro file executed at full speed, output on stdout, errors on stderr. */
#ifndef RR_HEADLESS_H
#define RR_HEADLESS_H

/// Runs PATH ("-" for stdin) after loading CONFIG (or NULL) and applying SETS ("NAME=VALUE",
/// `--set`); `reset all` returns there.  Returns the process exit status:
/// 0 all ran and every expect held, 1 an expect failed, 2 bad input, 130/143 interrupted.
int headless_run(const char *path, const char *config, const char *const *sets, int nsets);

#endif
