/* The key map: every key is a command line run through the one command table.  The default rows
 * are a table (one row per binding); a row whose command does not exist in this build yet (the
 * gaits, gates, ports) stays inactive and turns on by itself when its command lands. */
#ifndef RR_KEYS_H
#define RR_KEYS_H

#include <stdbool.h>
#include <stddef.h>

#define KEYMAP_MAX 160
#define KEY_CMD_LEN 200

/// One default binding: the keys, the command line they run, what it is for.
typedef struct KeyDefault {
    const char *keys;    ///< key names separated by blanks, e.g. "Up w"
    const char *command; ///< the command line
    const char *what;    ///< one line for `?` and the README
    const char *needs;   ///< command that must exist for the row to be active (NULL: the first word)
} KeyDefault;

/// The default rows, ended by a row with keys == NULL.
extern const KeyDefault keys_defaults[];

typedef struct KeyBinding {
    int key;                    ///< curses key code
    char command[KEY_CMD_LEN];  ///< the command line run
    char what[80];              ///< description ("" for a user binding)
} KeyBinding;

typedef struct KeyMap {
    KeyBinding b[KEYMAP_MAX];
    int n;
} KeyMap;

/// Loads the default rows whose command exists.
void keys_default(KeyMap *km);
/// The binding of KEY, or NULL.
const KeyBinding *keys_lookup(const KeyMap *km, int key);
/// Binds KEY to COMMAND (replacing any binding); an empty COMMAND removes it.  Returns 0 or -1.
int keys_bind(KeyMap *km, int key, const char *command, const char *what, char *err, size_t errsz);
/// Parses a key name: a printable character, ^X, Up Down Left Right Space Tab Enter Esc
/// Backspace Del Ins Home End PgUp PgDn F1..F12.  Returns 0 or -1.
int keys_parse_name(const char *name, int *key);
/// The name of KEY as keys_parse_name reads it.
void keys_name(int key, char *buf, size_t bufsz);
/// Key names for completion, ended by NULL.
extern const char *const keys_names[];
/// True when the row's command exists in this build.
bool keys_default_active(const KeyDefault *d);

#endif
