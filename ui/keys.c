#include "keys.h"

#include <curses.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "cmd.h"

/* Terminals send no key-up events, so a held key only repeats its key-down: every binding is a
 * latched command (a held key runs the same idempotent command again), never a "while held".
 * Forward is +x (theta_dot > 0): the core is driven with a negative torque, since a positive tau
 * on the core rolls the ball towards -x (see docs/models.md). */
const KeyDefault keys_defaults[] = {
    {"Up w", "torque -1", "drive forward (+x): steady 1 N m on the core, latched", NULL},
    {"Down s", "torque 1", "drive reverse (-x): steady 1 N m, latched", NULL},
    {"Space", "torque off", "stop driving (the ball coasts; friction stops it)", NULL},
    {"]", "drive torque up", "torque 0.25 N m more, the direction kept (prints the drive)", NULL},
    {"[", "drive torque down", "torque 0.25 N m less (prints the drive)", NULL},
    {"}", "drive speed up", "the forward/reverse gait's speed set point 0.2 rad/s up", NULL},
    {"{", "drive speed down", "... 0.2 rad/s down (from full push: below the rate now)", NULL},
    {"f", "torque -1 for 1", "forward pulse: 1 N m for 1 s (thesis Fig 4.4)", NULL},
    {"b", "torque 1 for 1", "reverse pulse: 1 N m for 1 s", NULL},
    /* Gaits: one row each; active once the `gait` command exists. */
    {"W", "gait forward", "forward gait (Table 2.2, closed loop)", NULL},
    {"S", "gait reverse", "reverse gait", NULL},
    {"Left a", "gait turn-left", "circular turn to the left", NULL},
    {"Right d", "gait turn-right", "circular turn to the right", NULL},
    {"z", "gait slide-left", "slide sideways to the left (Fig 2.7)", NULL},
    {"Z", "gait slide-right", "slide sideways to the right (Fig 2.7)", NULL},
    {"x", "gait angular 15", "angular step: turn 15 degrees on the spot", NULL},
    {"j", "gait jump", "jump: cores thrown against closed gates", NULL},
    {"Backspace", "gait stop", "stop the gait", NULL},
    /* Gates and ports by hand: active once `gate` / `port` exist. */
    {"F1", "cycle gate G1", "gate G1: next function (I, II, III)", "gate"},
    {"F2", "cycle gate G2", "gate G2: next function", "gate"},
    {"F3", "cycle gate G3", "gate G3: next function", "gate"},
    {"F4", "cycle gate G4", "gate G4: next function", "gate"},
    {"F5", "cycle port P1", "port P1: next mode (O, S, I, T)", "port"},
    {"F6", "cycle port P2", "port P2: next mode", "port"},
    {"F7", "cycle port P3", "port P3: next mode", "port"},
    {"F8", "cycle port P4", "port P4: next mode", "port"},
    /* Time and the simulation. */
    {"p", "pause", "pause / resume the simulation (and a macro playing)", NULL},
    {"n .", "step", "one physics step (pauses first)", NULL},
    {"g", "step gait", "run to the gait's next state change, then pause", NULL},
    {"+ =", "speed up", "time scale x2 (up to 64)", NULL},
    {"-", "speed down", "time scale /2 (down to 1/64)", NULL},
    {"0", "speed 1", "real time", NULL},
    {"r", "reset", "zero the state and time", NULL},
    {"1", "model analytic", "analytic planar model", NULL},
    {"2", "model arm", "Box2D arm rig", NULL},
    {"3", "model tubes", "Box2D tube network", NULL},
    {"v", "plot next", "plot the next set of series", NULL},
    {"Tab", "layout next", "next layout: which panels sit beside the cross-section", NULL},
    /* The dashboard itself. */
    {"Esc", "play stop", "stop the macro playing", NULL},
    {":", "cmdline", "open the command line", NULL},
    {"?", "keys", "list the keys", NULL},
    {"PgUp", "messages older", "scroll the message area back", NULL},
    {"PgDn", "messages newer", "scroll the message area forward", NULL},
    {"^L", "redraw", "repaint the screen", NULL},
    {"q ^C", "quit", "quit (^Z suspends)", NULL},
    {NULL, NULL, NULL, NULL},
};

typedef struct KeyNameRow {
    const char *name;
    int key;
} KeyNameRow;

static const KeyNameRow named[] = {
    {"Up", KEY_UP},         {"Down", KEY_DOWN},   {"Left", KEY_LEFT},   {"Right", KEY_RIGHT},
    {"Space", ' '},         {"Tab", '\t'},        {"Enter", '\n'},      {"Esc", 27},
    {"Backspace", KEY_BACKSPACE}, {"Del", KEY_DC}, {"Ins", KEY_IC},     {"Home", KEY_HOME},
    {"End", KEY_END},       {"PgUp", KEY_PPAGE},  {"PgDn", KEY_NPAGE},  {NULL, 0},
};

const char *const keys_names[] = {"Up", "Down", "Left", "Right", "Space", "Tab", "Enter", "Esc", "Backspace",
                                  "Del", "Ins", "Home", "End", "PgUp", "PgDn", "F1", "F2", "F3", "F4", "F5",
                                  "F6", "F7", "F8", "F9", "F10", "F11", "F12", NULL};

int keys_parse_name(const char *name, int *key)
{
    for (const KeyNameRow *r = named; r->name; r++)
        if (strcasecmp(r->name, name) == 0) {
            *key = r->key;
            return 0;
        }
    if ((name[0] == 'F' || name[0] == 'f') && name[1] >= '1' && name[1] <= '9') {
        int n = name[1] - '0';
        if (name[2] >= '0' && name[2] <= '9' && !name[3])
            n = n * 10 + name[2] - '0';
        else if (name[2])
            return -1;
        if (n < 1 || n > 12)
            return -1;
        *key = KEY_F(n);
        return 0;
    }
    if (name[0] == '^' && name[1] && !name[2]) {
        char c = name[1];
        if (c >= 'a' && c <= 'z')
            c = (char)(c - 'a' + 'A');
        if (c < '@' || c > '_')
            return -1;
        *key = c - '@';
        return 0;
    }
    if (name[0] && !name[1] && name[0] > ' ' && name[0] < 127) {
        *key = (unsigned char)name[0];
        return 0;
    }
    return -1;
}

void keys_name(int key, char *buf, size_t bufsz)
{
    for (const KeyNameRow *r = named; r->name; r++)
        if (r->key == key) {
            snprintf(buf, bufsz, "%s", r->name);
            return;
        }
    if (key == KEY_ENTER || key == '\r') {
        snprintf(buf, bufsz, "Enter");
    } else if (key == 127 || key == 8) {
        snprintf(buf, bufsz, "Backspace");
    } else if (key >= KEY_F(1) && key <= KEY_F(12)) {
        snprintf(buf, bufsz, "F%d", key - KEY_F0);
    } else if (key > 0 && key < 32) {
        snprintf(buf, bufsz, "^%c", key + '@');
    } else if (key > ' ' && key < 127) {
        snprintf(buf, bufsz, "%c", key);
    } else {
        snprintf(buf, bufsz, "<%d>", key);
    }
}

bool keys_default_active(const KeyDefault *d)
{
    char word[64];
    const char *need = d->needs;
    if (!need) {
        size_t n = strcspn(d->command, " ");
        if (n >= sizeof word)
            return false;
        memcpy(word, d->command, n);
        word[n] = '\0';
        need = word;
    }
    /* exact names only: a prefix of another command must not switch a row on */
    for (const Command *c = cmd_table; c->name; c++)
        if (strcmp(c->name, need) == 0)
            return true;
    return false;
}

const KeyBinding *keys_lookup(const KeyMap *km, int key)
{
    /* Terminals differ on what Enter and Backspace send; fold them. */
    if (key == KEY_ENTER || key == '\r')
        key = '\n';
    if (key == 127 || key == 8)
        key = KEY_BACKSPACE;
    for (int i = 0; i < km->n; i++)
        if (km->b[i].key == key)
            return &km->b[i];
    return NULL;
}

int keys_bind(KeyMap *km, int key, const char *command, const char *what, char *err, size_t errsz)
{
    if (key == KEY_ENTER || key == '\r')
        key = '\n';
    if (key == 127 || key == 8)
        key = KEY_BACKSPACE;
    int at = -1;
    for (int i = 0; i < km->n; i++)
        if (km->b[i].key == key)
            at = i;
    if (!command[0]) {
        if (at >= 0) {
            memmove(&km->b[at], &km->b[at + 1], sizeof km->b[0] * (size_t)(km->n - at - 1));
            km->n--;
        }
        return 0;
    }
    if (strlen(command) >= KEY_CMD_LEN) {
        snprintf(err, errsz, "bind: the command is too long (at most %d characters)", KEY_CMD_LEN - 1);
        return -1;
    }
    if (at < 0) {
        if (km->n == KEYMAP_MAX) {
            snprintf(err, errsz, "bind: at most %d keys can be bound", KEYMAP_MAX);
            return -1;
        }
        at = km->n++;
    }
    km->b[at].key = key;
    snprintf(km->b[at].command, sizeof km->b[at].command, "%s", command);
    snprintf(km->b[at].what, sizeof km->b[at].what, "%s", what ? what : "");
    return 0;
}

void keys_default(KeyMap *km)
{
    km->n = 0;
    for (const KeyDefault *d = keys_defaults; d->keys; d++) {
        if (!keys_default_active(d))
            continue;
        char names[64];
        snprintf(names, sizeof names, "%s", d->keys);
        char *save = NULL;
        for (char *tok = strtok_r(names, " ", &save); tok; tok = strtok_r(NULL, " ", &save)) {
            int key;
            char err[128];
            if (keys_parse_name(tok, &key) == 0)
                keys_bind(km, key, d->command, d->what, err, sizeof err);
        }
    }
}
