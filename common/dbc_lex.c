/*
 * dbc_lex.c - the DBC lexer and the token-level helpers the parser is built
 * from: one token of look-ahead, "expect" functions that record the first
 * error (file, line, column) and make every later call a no-op, and the
 * portability warnings (dbc.h, "Portability").
 */
#include "dbc_internal.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int dbc_fail_at(parser_t *p, int line, int column, const char *fmt, ...)
{
    if (p->status != 0)
        return p->status;
    p->status = -EINVAL;
    if (p->err != NULL) {
        va_list ap;
        p->err->line = line;
        p->err->column = column;
        va_start(ap, fmt);
        vsnprintf(p->err->message, sizeof(p->err->message), fmt, ap);
        va_end(ap);
    }
    return p->status;
}

/*
 * A construct this parser accepts but other DBC readers refuse (see dbc.h):
 * an error in strict mode, else reported through the warning callback.
 */
void dbc_warn_at(parser_t *p, int line, int column, const char *fmt, ...)
{
    if (p->status != 0 || p->opt == NULL || (!p->opt->strict && p->opt->warn == NULL))
        return;
    char text[DBC_ERROR_TEXT];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof(text), fmt, ap);
    va_end(ap);
    if (p->opt->strict) {
        dbc_fail_at(p, line, column, "%s", text);
        return;
    }
    dbc_error_t w = { .line = line, .column = column };
    snprintf(w.file, sizeof(w.file), "%s",
             p->dbc != NULL && p->dbc->name != NULL ? p->dbc->name : "<string>");
    snprintf(w.message, sizeof(w.message), "%s", text);
    p->opt->warn(p->opt->warn_ctx, &w);
}

int dbc_fail_nomem(parser_t *p)
{
    if (p->status == 0) {
        p->status = -ENOMEM;
        if (p->err != NULL) {
            p->err->line = 0;
            p->err->column = 0;
            snprintf(p->err->message, sizeof(p->err->message), "out of memory");
        }
    }
    return p->status;
}

/* Character classes by table: one look-up per character instead of a chain of comparisons. */
enum { C_SPACE = 1, C_IDENT = 2, C_DIGIT = 4 };

static const unsigned char char_class[256] = {
    [' '] = C_SPACE, ['\t'] = C_SPACE, ['\r'] = C_SPACE, ['\n'] = C_SPACE, ['\f'] = C_SPACE, ['\v'] = C_SPACE,
    ['_'] = C_IDENT, ['A'] = C_IDENT,  ['B'] = C_IDENT,  ['C'] = C_IDENT,  ['D'] = C_IDENT,  ['E'] = C_IDENT,
    ['F'] = C_IDENT, ['G'] = C_IDENT,  ['H'] = C_IDENT,  ['I'] = C_IDENT,  ['J'] = C_IDENT,  ['K'] = C_IDENT,
    ['L'] = C_IDENT, ['M'] = C_IDENT,  ['N'] = C_IDENT,  ['O'] = C_IDENT,  ['P'] = C_IDENT,  ['Q'] = C_IDENT,
    ['R'] = C_IDENT, ['S'] = C_IDENT,  ['T'] = C_IDENT,  ['U'] = C_IDENT,  ['V'] = C_IDENT,  ['W'] = C_IDENT,
    ['X'] = C_IDENT, ['Y'] = C_IDENT,  ['Z'] = C_IDENT,  ['a'] = C_IDENT,  ['b'] = C_IDENT,  ['c'] = C_IDENT,
    ['d'] = C_IDENT, ['e'] = C_IDENT,  ['f'] = C_IDENT,  ['g'] = C_IDENT,  ['h'] = C_IDENT,  ['i'] = C_IDENT,
    ['j'] = C_IDENT, ['k'] = C_IDENT,  ['l'] = C_IDENT,  ['m'] = C_IDENT,  ['n'] = C_IDENT,  ['o'] = C_IDENT,
    ['p'] = C_IDENT, ['q'] = C_IDENT,  ['r'] = C_IDENT,  ['s'] = C_IDENT,  ['t'] = C_IDENT,  ['u'] = C_IDENT,
    ['v'] = C_IDENT, ['w'] = C_IDENT,  ['x'] = C_IDENT,  ['y'] = C_IDENT,  ['z'] = C_IDENT,  ['0'] = C_DIGIT,
    ['1'] = C_DIGIT, ['2'] = C_DIGIT,  ['3'] = C_DIGIT,  ['4'] = C_DIGIT,  ['5'] = C_DIGIT,  ['6'] = C_DIGIT,
    ['7'] = C_DIGIT, ['8'] = C_DIGIT,  ['9'] = C_DIGIT,
};

static bool is_class(char c, unsigned cls)
{
    return (char_class[(unsigned char)c] & cls) != 0;
}

static bool is_ident_start(char c)
{
    return is_class(c, C_IDENT);
}

bool dbc_is_digit(char c)
{
    return is_class(c, C_DIGIT);
}

/*
 * The lexer scans with a pointer into the NUL-terminated source (every look-ahead stops at the NUL, so
 * reading up to it is always safe) and moves the position once per run of characters: a token of an
 * identifier, a number or a punctuation mark holds no newline, so its column is its start plus its length.
 * Only whitespace and strings, which may hold newlines, count lines character by character. (Under the
 * fuzzer's instrumentation a per-character helper with a bounds loop was most of the parse.)
 */
static void skip_to(parser_t *p, const char *to)
{
    for (const char *c = p->src + p->pos; c < to; c++) {
        if (*c == '\n') {
            p->line++;
            p->column = 1;
        } else {
            p->column++;
        }
    }
    p->pos = (size_t)(to - p->src);
}

/* The same over characters known to hold no newline. */
static void skip_flat(parser_t *p, const char *to)
{
    const size_t n = (size_t)(to - (p->src + p->pos));

    p->column += (int)n;
    p->pos += n;
}

static bool is_space(char c)
{
    return is_class(c, C_SPACE);
}

/* Past a number's digits, fraction and exponent, from @c (a sign or the first digit). */
static const char *scan_number(const char *c)
{
    c++; /* sign or first digit */
    while (dbc_is_digit(*c) || *c == '.')
        c++;
    if ((*c == 'e' || *c == 'E') &&
        (dbc_is_digit(c[1]) || ((c[1] == '-' || c[1] == '+') && dbc_is_digit(c[2])))) {
        c += 2;
        while (dbc_is_digit(*c))
            c++;
    }
    return c;
}

/* Reads the next token into p->ahead. An unterminated string is an error. */
void dbc_lex(parser_t *p)
{
    tok_t *t = &p->ahead;
    const char *c = p->src + p->pos;

    for (;;) {
        if (is_space(*c)) {
            c++;
        } else if (c[0] == '/' && c[1] == '/') {
            /* Not DBC, but some generators write // comments: skip to end of line. */
            while (*c != '\0' && *c != '\n')
                c++;
        } else {
            break;
        }
    }
    skip_to(p, c);
    t->line = p->line;
    t->column = p->column;
    t->text = c;
    t->len = 0;
    if (*c == '\0') {
        t->kind = TOK_EOF;
        return;
    }
    if (is_ident_start(*c)) {
        while (is_class(*c, C_IDENT | C_DIGIT))
            c++;
        t->kind = TOK_IDENT;
    } else if (dbc_is_digit(*c) ||
               ((*c == '-' || *c == '+') && (dbc_is_digit(c[1]) || (c[1] == '.' && dbc_is_digit(c[2]))))) {
        c = scan_number(c);
        t->kind = TOK_NUMBER;
    } else if (*c == '"') {
        const char *q = c + 1;

        for (;;) {
            if (*q == '\0') {
                skip_to(p, q);
                dbc_fail_at(p, t->line, t->column, "unterminated string");
                t->kind = TOK_EOF;
                t->len = 0;
                return;
            }
            if (*q == '\\' && q[1] != '\0') {
                q += 2;
                continue;
            }
            if (*q == '"')
                break;
            q++;
        }
        t->text = c + 1;
        t->len = (size_t)(q - (c + 1));
        skip_to(p, q + 1); /* the closing quote too */
        t->kind = TOK_STRING;
        return;
    } else {
        t->kind = strchr(":|@()[],;+-", *c) != NULL ? TOK_PUNCT : TOK_BAD;
        c++;
    }
    skip_flat(p, c);
    t->len = (size_t)(c - t->text);
}

tok_t dbc_take(parser_t *p)
{
    tok_t t = p->ahead;
    p->last = t;
    dbc_lex(p);
    return t;
}

bool dbc_tok_is(const tok_t *t, tok_kind_t kind, const char *text)
{
    return t->kind == kind && strlen(text) == t->len && memcmp(t->text, text, t->len) == 0;
}

bool dbc_ahead_is_punct(const parser_t *p, char c)
{
    return p->ahead.kind == TOK_PUNCT && p->ahead.text[0] == c;
}

bool dbc_ahead_is_ident(const parser_t *p, const char *text)
{
    return dbc_tok_is(&p->ahead, TOK_IDENT, text);
}

/* A printable description of a token for error messages. */
void dbc_describe(const tok_t *t, char *buf, size_t size)
{
    switch (t->kind) {
    case TOK_EOF:
        snprintf(buf, size, "end of file");
        break;
    case TOK_STRING:
        snprintf(buf, size, "string \"%.*s\"", (int)(t->len > 40 ? 40 : t->len), t->text);
        break;
    case TOK_BAD:
        if ((unsigned char)t->text[0] >= 0x20 && (unsigned char)t->text[0] < 0x7f)
            snprintf(buf, size, "'%c'", t->text[0]);
        else
            snprintf(buf, size, "byte 0x%02x", (unsigned char)t->text[0]);
        break;
    default:
        snprintf(buf, size, "'%.*s'", (int)(t->len > 40 ? 40 : t->len), t->text);
        break;
    }
}

int dbc_fail_expected(parser_t *p, const tok_t *t, const char *what)
{
    char d[64];
    dbc_describe(t, d, sizeof(d));
    return dbc_fail_at(p, t->line, t->column, "expected %s, found %s", what, d);
}

int dbc_expect_punct(parser_t *p, char c)
{
    if (p->status != 0)
        return p->status;
    if (!dbc_ahead_is_punct(p, c)) {
        char what[8];
        snprintf(what, sizeof(what), "'%c'", c);
        return dbc_fail_expected(p, &p->ahead, what);
    }
    dbc_take(p);
    return 0;
}

char *dbc_dup_text(parser_t *p, const char *text, size_t len)
{
    char *s = malloc(len + 1);
    if (s == NULL) {
        dbc_fail_nomem(p);
        return NULL;
    }
    memcpy(s, text, len);
    s[len] = '\0';
    return s;
}

/* A string token's contents with \" and \\ unescaped. */
static char *dup_string(parser_t *p, const tok_t *t)
{
    char *s = malloc(t->len + 1);
    size_t n = 0;
    if (s == NULL) {
        dbc_fail_nomem(p);
        return NULL;
    }
    for (size_t i = 0; i < t->len; i++) {
        if (t->text[i] == '\\' && i + 1 < t->len && (t->text[i + 1] == '"' || t->text[i + 1] == '\\'))
            i++;
        s[n++] = t->text[i];
    }
    s[n] = '\0';
    return s;
}

/* *out is written on every path (the look-ahead on failure): callers test the
 * status, but the compiler cannot always see that a failure is never 0 when
 * dbc_fail_at() is not inlined (arm64 gcc 12 warns -Wmaybe-uninitialized). */
int dbc_expect_ident(parser_t *p, const char *what, tok_t *out)
{
    *out = p->ahead;
    if (p->status != 0)
        return p->status;
    if (p->ahead.kind != TOK_IDENT)
        return dbc_fail_expected(p, &p->ahead, what);
    *out = dbc_take(p);
    return 0;
}

int dbc_expect_string(parser_t *p, const char *what, char **out)
{
    if (p->status != 0)
        return p->status;
    if (p->ahead.kind != TOK_STRING)
        return dbc_fail_expected(p, &p->ahead, what);
    tok_t t = dbc_take(p);
    *out = dup_string(p, &t);
    /* dbc_take() already lexed the next token, which may have failed: then own nothing. */
    if (p->status != 0) {
        free(*out);
        *out = NULL;
    }
    return p->status;
}

bool dbc_number_is_integer(const tok_t *t)
{
    for (size_t i = 0; i < t->len; i++)
        if (t->text[i] == '.' || t->text[i] == 'e' || t->text[i] == 'E')
            return false;
    return true;
}

int dbc_expect_double(parser_t *p, const char *what, double *out)
{
    if (p->status != 0)
        return p->status;
    if (p->ahead.kind != TOK_NUMBER)
        return dbc_fail_expected(p, &p->ahead, what);
    tok_t t = dbc_take(p);
    char buf[64];
    if (t.len >= sizeof(buf))
        return dbc_fail_at(p, t.line, t.column, "number too long for %s", what);
    memcpy(buf, t.text, t.len);
    buf[t.len] = '\0';
    char *end = NULL;
    errno = 0;
    double v = strtod(buf, &end);
    if (end == buf || *end != '\0' || errno == ERANGE || !isfinite(v))
        return dbc_fail_at(p, t.line, t.column, "bad number '%s' for %s", buf, what);
    *out = v;
    return 0;
}

/* An integer token in [lo, hi]. */
int dbc_expect_int(parser_t *p, const char *what, int64_t lo, int64_t hi, int64_t *out, tok_t *where)
{
    if (where != NULL) /* written on every path, as in dbc_expect_ident() */
        *where = p->ahead;
    if (p->status != 0)
        return p->status;
    if (p->ahead.kind != TOK_NUMBER || !dbc_number_is_integer(&p->ahead))
        return dbc_fail_expected(p, &p->ahead, what);
    tok_t t = dbc_take(p);
    if (where != NULL)
        *where = t;
    char buf[32];
    if (t.len >= sizeof(buf))
        return dbc_fail_at(p, t.line, t.column, "%s out of range", what);
    memcpy(buf, t.text, t.len);
    buf[t.len] = '\0';
    char *end = NULL;
    errno = 0;
    long long v = strtoll(buf, &end, 10);
    if (*end != '\0' || errno == ERANGE || v < lo || v > hi)
        return dbc_fail_at(p, t.line, t.column, "%s %s out of range %lld..%lld", what, buf, (long long)lo,
                           (long long)hi);
    *out = (int64_t)v;
    return 0;
}

/* Grows a dynamic array by one zeroed element; returns it or NULL (ENOMEM recorded). */
void *dbc_grow(parser_t *p, void **array, size_t *count, size_t elem)
{
    void *n = realloc(*array, (*count + 1) * elem);
    if (n == NULL) {
        dbc_fail_nomem(p);
        return NULL;
    }
    *array = n;
    void *e = (char *)n + *count * elem;
    memset(e, 0, elem);
    (*count)++;
    return e;
}

/* Skips tokens up to and including the next ';' (strings may contain ';'). */
int dbc_skip_statement(parser_t *p)
{
    while (p->status == 0 && p->ahead.kind != TOK_EOF && !dbc_ahead_is_punct(p, ';'))
        dbc_take(p);
    return dbc_expect_punct(p, ';');
}

/* Skips the rest of the current line (for BS_ and the NS_ head). */
void dbc_skip_line(parser_t *p, int line)
{
    while (p->status == 0 && p->ahead.kind != TOK_EOF && p->ahead.line == line)
        dbc_take(p);
}

/*
 * Line-based DBC readers match each of these statements as one line: warn
 * when the statement that started at kw ended (last token taken) on another.
 */
void dbc_check_one_line(parser_t *p, const tok_t *kw)
{
    if (p->status == 0 && p->last.line != kw->line)
        dbc_warn_at(p, kw->line, kw->column,
                    "%.*s statement continues on line %d (line-based DBC readers need it on one line)",
                    (int)kw->len, kw->text, p->last.line);
}

bool dbc_ident_is(const tok_t *t, const char *s)
{
    return dbc_tok_is(t, TOK_IDENT, s);
}
