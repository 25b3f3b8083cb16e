#include "parser.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

void ini_init(struct ini *ini) {
  memset(ini, 0, sizeof(*ini));
  ini->blamed = -1;
}

void ini_free(struct ini *ini) {
  for (int i = 0; i < ini->n; i++) {
    free(ini->entry[i].key);
    free(ini->entry[i].value);
    free(ini->entry[i].file);
  }
  for (int i = 0; i < ini->n_known; i++) free(ini->known[i]);
  for (int i = 0; i < ini->n_problems; i++) free(ini->problem[i].msg);
  for (int i = 0; i < ini->n_notes; i++) free(ini->note[i]);
  free(ini->entry);
  free(ini->known);
  free(ini->problem);
  free(ini->note);
  ini_init(ini);
}

static char *dup_string(const char *s, size_t n) {
  char *d = malloc(n + 1);
  if (d == NULL) return NULL;
  memcpy(d, s, n);
  d[n] = '\0';
  return d;
}

/* Appends a copy of text to a growing array of strings; a failed allocation loses it (problems and
 * notes are then incomplete, which ini_report says by counting). */
static int push_string(char ***array, int *n, int *cap, const char *text) {
  if (*n == *cap) {
    int new_cap = *cap ? 2 * *cap : 16;
    char **a = realloc(*array, (size_t)new_cap * sizeof(*a));
    if (a == NULL) return 0;
    *array = a;
    *cap = new_cap;
  }
  char *d = dup_string(text, strlen(text));
  if (d == NULL) return 0;
  (*array)[(*n)++] = d;
  return 1;
}

static int find_any(const struct ini *ini, const char *key) {
  for (int i = 0; i < ini->n; i++)
    if (strcmp(ini->entry[i].key, key) == 0) return i;
  return -1;
}

/* masked entries are absent for every lookup */
static int find_entry(const struct ini *ini, const char *key) {
  int i = find_any(ini, key);
  return i >= 0 && ini->entry[i].masked ? -1 : i;
}

void ini_problem(struct ini *ini, const char *absent_key, const char *fmt, ...) {
  char text[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  for (int i = 0; i < ini->n_problems; i++) /* two readers of one key find the same problem */
    if (strcmp(ini->problem[i].msg, text) == 0) return;
  if (ini->n_problems == ini->cap_problems) {
    int cap = ini->cap_problems ? 2 * ini->cap_problems : 16;
    struct ini_problem *p = realloc(ini->problem, (size_t)cap * sizeof(*p));
    if (p == NULL) return;
    ini->problem = p;
    ini->cap_problems = cap;
  }
  struct ini_problem *p = &ini->problem[ini->n_problems];
  p->msg = dup_string(text, strlen(text));
  if (p->msg == NULL) return;
  snprintf(p->absent, sizeof p->absent, "%s", absent_key ? absent_key : "");
  ini->n_problems++;
}

void ini_note(struct ini *ini, const char *fmt, ...) {
  char text[8192]; /* a note may list 40 keys with their places (input_class.c) */
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  for (int i = 0; i < ini->n_notes; i++)
    if (strcmp(ini->note[i], text) == 0) return;
  push_string(&ini->note, &ini->n_notes, &ini->cap_notes, text);
}

void ini_print_notes(struct ini *ini, FILE *f) {
  for (int i = 0; i < ini->n_notes; i++) fprintf(f, "note: %s\n", ini->note[i]);
}

void ini_blame_reset(struct ini *ini) {
  ini->blamed = -1;
  ini->absent[0] = '\0';
}

int ini_blamed(const struct ini *ini) { return ini->blamed; }

void ini_mask(struct ini *ini, int entry) {
  if (entry >= 0 && entry < ini->n) ini->entry[entry].masked = 1;
}

int ini_any_masked(const struct ini *ini) {
  for (int i = 0; i < ini->n; i++)
    if (ini->entry[i].masked) return 1;
  return 0;
}

void ini_unmask_all(struct ini *ini) {
  for (int i = 0; i < ini->n; i++) ini->entry[i].masked = 0;
}

static int set_entry(struct ini *ini, const char *key, const char *value, const char *file, int line, int load,
                     vf_err *err) {
  VF_CHECK(err, strlen(key) < INI_KEY_SIZE, "%s:%d: key '%.40s...' is too long", file, line, key);
  int i = find_any(ini, key);
  if (i >= 0 && load > 0 && ini->entry[i].load == load) {
    /* CLASS refuses this too: which of the two was meant is anyone's guess */
    ini_problem(ini, NULL, "%s:%d: key '%s' is given twice in this file (first at line %d); keep one", file, line,
                key, ini->entry[i].line);
    return VF_OK;
  }
  if (i < 0) {
    if (ini->n == ini->cap) {
      int cap = ini->cap ? 2 * ini->cap : 32;
      struct ini_entry *e = realloc(ini->entry, (size_t)cap * sizeof(*e));
      VF_CHECK(err, e != NULL, "out of memory reading %s", file);
      ini->entry = e;
      ini->cap = cap;
    }
    i = ini->n++;
    memset(&ini->entry[i], 0, sizeof(ini->entry[i]));
    ini->entry[i].key = dup_string(key, strlen(key));
  } else {
    free(ini->entry[i].value);
    free(ini->entry[i].file);
  }
  struct ini_entry *e = &ini->entry[i];
  e->value = dup_string(value, strlen(value));
  e->file = dup_string(file, strlen(file));
  e->line = line;
  e->read = 0;
  e->load = load;
  e->masked = 0;
  VF_CHECK(err, e->key && e->value && e->file, "out of memory reading %s", file);
  return VF_OK;
}

int ini_set(struct ini *ini, const char *key, const char *value, const char *file, int line, vf_err *err) {
  if (value[strspn(value, " \t")] == '\0') return VF_OK; /* CLASS: an empty value means "not set" */
  return set_entry(ini, key, value, file, line, 0, err);
}

/* Trims [*b, *e) of blanks. */
static void trim(const char **b, const char **e) {
  while (*b < *e && isspace((unsigned char)**b)) (*b)++;
  while (*e > *b && isspace((unsigned char)(*e)[-1])) (*e)--;
}

int ini_load_string(struct ini *ini, const char *text, const char *name, vf_err *err) {
  int line = 0, n_prose = 0, first_prose = 0, load = ++ini->n_loads;
  const char *p = text;
  if (strncmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3; /* a UTF-8 byte-order mark, as some editors write */
  char first[64] = "";
  while (*p) {
    line++;
    const char *eol = strchr(p, '\n');
    if (eol == NULL) eol = p + strlen(p);
    const char *hash = memchr(p, '#', (size_t)(eol - p));
    const char *end = hash ? hash : eol;
    const char *eq = memchr(p, '=', (size_t)(end - p));
    const char *kb = p, *ke = eq ? eq : end;
    trim(&kb, &ke);
    if (eq == NULL) {
      /* CLASS skips lines without '=' (its explanatory files hold prose); counted, so that a
       * forgotten '=' is visible */
      if (kb < ke && n_prose++ == 0) {
        first_prose = line;
        snprintf(first, sizeof first, "%.*s", (int)(ke - kb > 40 ? 40 : ke - kb), kb);
      }
    } else {
      const char *vb = eq + 1, *ve = end;
      trim(&vb, &ve);
      VF_CHECK(err, ke > kb, "%s:%d: a value without a key", name, line);
      VF_CHECK(err, ke - kb < INI_KEY_SIZE, "%s:%d: key is too long", name, line);
      for (const char *c = kb; c < ke; c++)
        VF_CHECK(err, isprint((unsigned char)*c), "%s:%d: key contains a non-printable character", name, line);
      char key[INI_KEY_SIZE];
      memcpy(key, kb, (size_t)(ke - kb));
      key[ke - kb] = '\0';
      /* CLASS: an empty value means the key is not set */
      if (ve > vb) {
        char *value = dup_string(vb, (size_t)(ve - vb));
        VF_CHECK(err, value != NULL, "out of memory reading %s", name);
        int status = set_entry(ini, key, value, name, line, load, err);
        free(value);
        VF_TRY(err, status);
      }
    }
    p = *eol ? eol + 1 : eol;
  }
  if (n_prose > 0)
    ini_note(ini, "%s: %d line%s without '=' skipped, as CLASS does (the first: line %d, '%s')", name, n_prose,
             n_prose > 1 ? "s" : "", first_prose, first);
  return VF_OK;
}

int ini_load_file(struct ini *ini, const char *path, vf_err *err) {
  FILE *f = fopen(path, "rb");
  VF_CHECK(err, f != NULL, "cannot open input file '%s': %s", path, strerror(errno));
  size_t cap = 4096, n = 0;
  char *text = malloc(cap);
  int status = VF_OK;
  if (text == NULL) VF_FAIL_GOTO(err, status, done, "out of memory reading %s", path);
  size_t got;
  while ((got = fread(text + n, 1, cap - n - 1, f)) > 0) {
    n += got;
    if (n + 1 == cap) {
      char *t = realloc(text, 2 * cap);
      if (t == NULL) VF_FAIL_GOTO(err, status, done, "out of memory reading %s", path);
      text = t;
      cap *= 2;
    }
  }
  if (ferror(f)) VF_FAIL_GOTO(err, status, done, "cannot read input file '%s'", path);
  text[n] = '\0';
  if (memchr(text, '\0', n) != NULL) VF_FAIL_GOTO(err, status, done, "%s: not a text file (contains NUL bytes)", path);
  VF_TRY_GOTO(err, ini_load_string(ini, text, path, err), status, done);
done:
  free(text);
  fclose(f);
  return status;
}

static void remember_key(struct ini *ini, const char *key) {
  for (int i = 0; i < ini->n_known; i++)
    if (strcmp(ini->known[i], key) == 0) return;
  if (ini->n_known == ini->cap_known) {
    int cap = ini->cap_known ? 2 * ini->cap_known : 64;
    char **k = realloc(ini->known, (size_t)cap * sizeof(*k));
    if (k == NULL) return; /* suggestions are a courtesy: losing one is not an error */
    ini->known = k;
    ini->cap_known = cap;
  }
  char *d = dup_string(key, strlen(key));
  if (d) ini->known[ini->n_known++] = d;
}

const struct ini_entry *ini_lookup(struct ini *ini, const char *key) {
  remember_key(ini, key);
  int i = find_entry(ini, key);
  if (i < 0) return NULL;
  ini->entry[i].read = 1;
  return &ini->entry[i];
}

const char *ini_where(struct ini *ini, const char *key, char *buf, size_t size) {
  int i = find_entry(ini, key);
  ini->blamed = i;
  if (i < 0) {
    snprintf(buf, size, "key '%s'", key);
  } else if (ini->entry[i].line > 0) {
    snprintf(buf, size, "%s:%d: key '%s'", ini->entry[i].file, ini->entry[i].line, key);
  } else {
    snprintf(buf, size, "%s: key '%s'", ini->entry[i].file, key);
  }
  return buf;
}

const char *ini_where_absent(struct ini *ini, const char *absent_key, const char *where_key, char *buf,
                             size_t size) {
  ini_where(ini, where_key, buf, size);
  snprintf(ini->absent, sizeof ini->absent, "%s", absent_key);
  return buf;
}

/* A parse error blames its entry, like ini_where. */
static void blame(struct ini *ini, const struct ini_entry *e) { ini->blamed = (int)(e - ini->entry); }

static int parse_double(const struct ini_entry *e, const char *text, size_t len, double *out, vf_err *err) {
  char buf[128];
  VF_CHECK(err, len > 0 && len < sizeof(buf), "%s:%d: key '%s': cannot read '%.*s' as a number", e->file,
           e->line, e->key, (int)(len > 60 ? 60 : len), text);
  memcpy(buf, text, len);
  buf[len] = '\0';
  char *end;
  errno = 0;
  double v = strtod(buf, &end);
  while (isspace((unsigned char)*end)) end++;
  VF_CHECK(err, end != buf && *end == '\0', "%s:%d: key '%s': cannot read '%s' as a number", e->file,
           e->line, e->key, buf);
  VF_CHECK(err, isfinite(v) && errno != ERANGE, "%s:%d: key '%s': '%s' is not a finite number", e->file,
           e->line, e->key, buf);
  *out = v;
  return VF_OK;
}

int ini_get_double(struct ini *ini, const char *key, double *out, int *found, vf_err *err) {
  const struct ini_entry *e = ini_lookup(ini, key);
  if (found) *found = e != NULL;
  if (e == NULL) return VF_OK;
  blame(ini, e);
  VF_TRY(err, parse_double(e, e->value, strlen(e->value), out, err));
  return VF_OK;
}

int ini_get_int(struct ini *ini, const char *key, int *out, int *found, vf_err *err) {
  double v = 0;
  int here = 0;
  VF_TRY(err, ini_get_double(ini, key, &v, &here, err));
  if (found) *found = here;
  if (!here) return VF_OK;
  const struct ini_entry *e = ini_lookup(ini, key);
  VF_CHECK(err, v == floor(v) && fabs(v) < 2e9, "%s:%d: key '%s': '%s' is not an integer", e->file, e->line,
           key, e->value);
  *out = (int)v;
  return VF_OK;
}

int ini_get_bool(struct ini *ini, const char *key, int *out, int *found, vf_err *err) {
  const struct ini_entry *e = ini_lookup(ini, key);
  if (found) *found = e != NULL;
  if (e == NULL) return VF_OK;
  blame(ini, e);
  char c = (char)tolower((unsigned char)e->value[0]);
  if (c == 'y' || strcasecmp(e->value, "true") == 0 || strcasecmp(e->value, "t") == 0 || strcmp(e->value, "1") == 0) {
    *out = 1;
    return VF_OK;
  }
  if (c == 'n' || strcasecmp(e->value, "false") == 0 || strcasecmp(e->value, "f") == 0 || strcmp(e->value, "0") == 0) {
    *out = 0;
    return VF_OK;
  }
  VF_FAIL(err, "%s:%d: key '%s': expected yes or no, found '%s'", e->file, e->line, key, e->value);
}

int ini_get_string(struct ini *ini, const char *key, char *out, size_t size, int *found, vf_err *err) {
  const struct ini_entry *e = ini_lookup(ini, key);
  if (found) *found = e != NULL;
  if (e == NULL) return VF_OK;
  blame(ini, e);
  VF_CHECK(err, strlen(e->value) < size, "%s:%d: key '%s': value longer than %zu characters", e->file, e->line,
           key, size - 1);
  strcpy(out, e->value);
  return VF_OK;
}

int ini_get_double_list(struct ini *ini, const char *key, double *out, int max, int *n, int *found,
                        vf_err *err) {
  const struct ini_entry *e = ini_lookup(ini, key);
  if (found) *found = e != NULL;
  if (e == NULL) return VF_OK;
  blame(ini, e);
  int count = 0;
  const char *p = e->value;
  /* items separated by one comma and/or blanks (CLASS's commas; Cobaya writes `z_pk = 1 0.5 0`) */
  for (;;) {
    while (isspace((unsigned char)*p)) p++;
    const char *b = p;
    while (*p && *p != ',' && !isspace((unsigned char)*p)) p++;
    VF_CHECK(err, count < max, "%s:%d: key '%s': more than %d values", e->file, e->line, key, max);
    VF_TRY(err, parse_double(e, b, (size_t)(p - b), &out[count], err));
    count++;
    while (isspace((unsigned char)*p)) p++;
    if (*p == ',') p++;
    else if (*p == '\0') break;
  }
  *n = count;
  return VF_OK;
}

int ini_get_one_of(struct ini *ini, const char *const *keys, int n, int *which, vf_err *err) {
  *which = -1;
  for (int i = 0; i < n; i++) {
    if (ini_lookup(ini, keys[i]) == NULL) continue;
    if (*which >= 0) {
      char a[256], b[256];
      VF_FAIL(err, "%s and %s: the same quantity is given twice; keep one",
              ini_where(ini, keys[*which], a, sizeof(a)), ini_where(ini, keys[i], b, sizeof(b)));
    }
    *which = i;
  }
  return VF_OK;
}

/* Edit distance, for "did you mean" suggestions. */
static int distance(const char *a, const char *b, int fold_case) {
  size_t la = strlen(a), lb = strlen(b);
  if (la >= INI_KEY_SIZE || lb >= INI_KEY_SIZE) return 1 << 20;
  int row[INI_KEY_SIZE + 1];
  for (size_t j = 0; j <= lb; j++) row[j] = (int)j;
  for (size_t i = 1; i <= la; i++) {
    int diag = row[0];
    row[0] = (int)i;
    for (size_t j = 1; j <= lb; j++) {
      int up = row[j];
      int cost = fold_case ? tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]) : a[i - 1] != b[j - 1];
      int best = diag + cost;
      if (up + 1 < best) best = up + 1;
      if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  return row[lb];
}

/* The nearest key looked up to an unread key, or NULL when none is close: nearest ignoring case, ties
 * going to the nearest with case (omgea_b: omega_b, not Omega_b). */
static const char *nearest_known(const struct ini *ini, const char *key) {
  int best = -1, best_d = 1 << 20, best_exact = 1 << 20;
  for (int j = 0; j < ini->n_known; j++) {
    int d = distance(key, ini->known[j], 1);
    int exact = distance(key, ini->known[j], 0);
    if (d < best_d || (d == best_d && exact < best_exact)) {
      best_d = d;
      best_exact = exact;
      best = j;
    }
  }
  return best >= 0 && best_d <= 1 + (int)strlen(key) / 3 ? ini->known[best] : NULL;
}

/* Problems beyond this many are counted, not listed: the first ones are fixed first anyway. */
#define INI_MAX_LISTED 60

int ini_report(struct ini *ini, int complete, vf_err *err) {
  const char *suggested[INI_MAX_LISTED];
  int n_suggested = 0;
  for (int i = 0; complete && i < ini->n; i++) {
    const struct ini_entry *e = &ini->entry[i];
    if (e->read || e->masked) continue;
    const char *near = nearest_known(ini, e->key);
    if (near != NULL) {
      ini_problem(ini, NULL, "%s:%d: unknown key '%s' (did you mean '%s'?)", e->file, e->line, e->key, near);
      if (n_suggested < INI_MAX_LISTED) suggested[n_suggested++] = near;
    } else {
      ini_problem(ini, NULL, "%s:%d: unknown key '%s'", e->file, e->line, e->key);
    }
  }
  /* "Omega_vf: needs its mass" when m_vf was misspelled: the misspelling is the problem */
  int kept = 0;
  for (int i = 0; i < ini->n_problems; i++) {
    int explained = 0;
    for (int j = 0; j < n_suggested && ini->problem[i].absent[0]; j++)
      explained |= strcmp(ini->problem[i].absent, suggested[j]) == 0;
    /* absent because its value was wrong, which is reported already */
    int k = ini->problem[i].absent[0] ? find_any(ini, ini->problem[i].absent) : -1;
    explained |= k >= 0 && ini->entry[k].masked;
    if (explained)
      free(ini->problem[i].msg);
    else
      ini->problem[kept++] = ini->problem[i];
  }
  ini->n_problems = kept;
  if (kept == 0) return VF_OK;
  if (kept == 1) VF_FAIL(err, "%s", ini->problem[0].msg);
  char list[VF_ERR_MSG_SIZE - 512];
  size_t len = 0;
  int listed = 0;
  for (; listed < kept && listed < INI_MAX_LISTED; listed++) {
    int n = snprintf(list + len, sizeof list - len - 64, "\n  %s", ini->problem[listed].msg);
    if (n < 0 || (size_t)n >= sizeof list - len - 64) break;
    len += (size_t)n;
  }
  list[len] = '\0';
  if (listed < kept) snprintf(list + len, sizeof list - len, "\n  ... and %d more", kept - listed);
  VF_FAIL(err, "the input has %d problems:%s", kept, list);
}
