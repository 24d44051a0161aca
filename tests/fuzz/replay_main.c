/// @file replay_main.c
/// The driver of a fuzz target without libFuzzer (any compiler): feeds every
/// file of the given corpus directories (or files) to LLVMFuzzerTestOneInput,
/// then, for each file, 64 mutations of it drawn from a fixed seed (byte
/// flips, insertions, deletions, truncations), so the replay also explores a
/// little around each seed. `--seeds DIR` writes the target's seed corpus.
/// Exit status: 0 every input ran (an invariant violation aborts), 2 usage or
/// an unreadable corpus, 77 no corpus files (skipped, with the reason).
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "d6_splitmix.h"
#include "fuzz.h"

#define MAX_INPUT (1u << 20)
#define MUTATIONS 64

struct d6_fuzz_seed_dir {
  const char *dir;
  unsigned count;
  int failed;
};

void d6_fuzz_emit(d6_fuzz_seeds_t *s, const void *data, size_t n) {
  char path[4096];
  snprintf(path, sizeof path, "%s/seed-%03u", s->dir, s->count++);
  FILE *f = fopen(path, "wb");
  if (f == NULL || (n > 0 && fwrite(data, 1, n, f) != n) || fclose(f) != 0) {
    fprintf(stderr, "fuzz: cannot write %s: %s\n", path, strerror(errno));
    s->failed = 1;
  }
}

static void mutate(const uint8_t *in, size_t n, uint8_t *out, size_t *out_n, uint64_t *rng) {
  size_t m = n;
  memcpy(out, in, n);
  const unsigned edits = 1u + (unsigned)(d6_splitmix64(rng) % 4u);
  for (unsigned e = 0; e < edits; ++e) {
    const uint64_t r = d6_splitmix64(rng);
    const size_t at = m > 0 ? (size_t)(r >> 8) % m : 0;
    switch (r % 5u) {
      case 0: /* flip a bit */
        if (m > 0) out[at] ^= (uint8_t)(1u << ((r >> 40) % 8u));
        break;
      case 1: /* random byte */
        if (m > 0) out[at] = (uint8_t)(r >> 48);
        break;
      case 2: /* insert a byte */
        if (m < MAX_INPUT) {
          memmove(out + at + 1, out + at, m - at);
          out[at] = (uint8_t)(r >> 48);
          ++m;
        }
        break;
      case 3: /* delete a byte */
        if (m > 0) {
          memmove(out + at, out + at + 1, m - at - 1);
          --m;
        }
        break;
      default: /* truncate */
        m = at;
        break;
    }
  }
  *out_n = m;
}

static int run_file(const char *path, unsigned index, uint8_t *buf, uint8_t *mut) {
  FILE *f = fopen(path, "rb");
  if (f == NULL) {
    fprintf(stderr, "fuzz: cannot open %s: %s\n", path, strerror(errno));
    return -1;
  }
  const size_t n = fread(buf, 1, MAX_INPUT - 1, f);
  fclose(f);
  LLVMFuzzerTestOneInput(buf, n);
  uint64_t rng = 0x5eed0000u + index;
  for (int k = 0; k < MUTATIONS; ++k) {
    size_t m = 0;
    mutate(buf, n, mut, &m, &rng);
    LLVMFuzzerTestOneInput(mut, m);
  }
  return 0;
}

static int cmp_names(const void *a, const void *b) {
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

int main(int argc, char **argv) {
  if (argc == 3 && strcmp(argv[1], "--seeds") == 0) {
    d6_fuzz_seeds_t s = {argv[2], 0, 0};
    if (mkdir(argv[2], 0755) != 0 && errno != EEXIST) {
      fprintf(stderr, "fuzz: cannot create %s: %s\n", argv[2], strerror(errno));
      return 2;
    }
    d6_fuzz_seeds(&s);
    printf("%s: %u seeds\n", argv[2], s.count);
    return s.failed ? 1 : 0;
  }
  if (argc < 2) {
    fprintf(stderr, "usage: %s CORPUS_DIR_OR_FILE... | --seeds DIR\n", argv[0]);
    return 2;
  }
  uint8_t *buf = malloc(MAX_INPUT), *mut = malloc(MAX_INPUT + 8);
  if (buf == NULL || mut == NULL) return 2;
  unsigned files = 0;
  int rc = 0;
  for (int a = 1; a < argc && rc == 0; ++a) {
    struct stat st;
    if (stat(argv[a], &st) != 0) {
      fprintf(stderr, "fuzz: %s: %s\n", argv[a], strerror(errno));
      rc = 2;
      break;
    }
    if (!S_ISDIR(st.st_mode)) {
      if (run_file(argv[a], files++, buf, mut) != 0) rc = 2;
      continue;
    }
    DIR *d = opendir(argv[a]);
    if (d == NULL) {
      fprintf(stderr, "fuzz: %s: %s\n", argv[a], strerror(errno));
      rc = 2;
      break;
    }
    char **names = NULL;
    size_t nn = 0, cap = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
      if (e->d_name[0] == '.') continue;
      if (nn == cap) {
        cap = cap ? 2 * cap : 64;
        char **grown = realloc(names, cap * sizeof *names);
        if (grown == NULL) break;
        names = grown;
      }
      names[nn++] = strdup(e->d_name);
    }
    closedir(d);
    if (nn > 0) qsort(names, nn, sizeof *names, cmp_names);
    for (size_t i = 0; i < nn; ++i) {
      char path[4096];
      snprintf(path, sizeof path, "%s/%s", argv[a], names[i]);
      if (rc == 0 && run_file(path, files++, buf, mut) != 0) rc = 2;
      free(names[i]);
    }
    free(names);
  }
  free(buf);
  free(mut);
  if (rc != 0) return rc;
  if (files == 0) {
    printf("fuzz: no corpus files given: nothing replayed (skipped)\n");
    return 77;
  }
  printf("fuzz: %u corpus files, %u inputs each with mutations: no invariant violated\n", files,
         1u + MUTATIONS);
  return 0;
}
