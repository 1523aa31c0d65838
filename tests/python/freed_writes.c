/*
 * freed_writes.c: finds writes into freed heap blocks on the way out of a
 * process (exit handlers and library destructors), where glibc's own checks
 * see them only if a later free happens to touch the damaged block.
 *
 * Built twice by tests/python/test_coupling_exit.py:
 *
 *   freed_writes.so      (LD_PRELOAD): after freed_writes_start(), free()
 *                        keeps every block it is given, filled with 0x5a and
 *                        never reused;
 *   freed_writes_end.so  (-DFREED_WRITES_END, loaded last with dlopen, so its
 *                        destructor runs after those of the libraries loaded
 *                        before it): checks the kept blocks, prints
 *                        "freed_writes: N blocks kept, M written after free"
 *                        (and the first written ones) on stderr and ends the
 *                        process with status 86 if M > 0.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <malloc.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#define POISON 0x5a

#ifndef FREED_WRITES_END

#define CAPACITY (1u << 21)

extern void __libc_free(void *);

static void *blocks[CAPACITY];
static size_t sizes[CAPACITY];
static size_t kept;
static int keeping;

void freed_writes_start(void) { __atomic_store_n(&keeping, 1, __ATOMIC_SEQ_CST); }

void free(void *p) {
    if (p && __atomic_load_n(&keeping, __ATOMIC_SEQ_CST)) {
        size_t k = __atomic_fetch_add(&kept, 1, __ATOMIC_SEQ_CST);
        if (k < CAPACITY) {
            size_t n = malloc_usable_size(p);
            memset(p, POISON, n);
            blocks[k] = p;
            sizes[k] = n;
            return;
        }
    }
    __libc_free(p);
}

/* The number of kept blocks whose bytes changed; the first few on stderr. */
size_t freed_writes_report(void) {
    __atomic_store_n(&keeping, 0, __ATOMIC_SEQ_CST);
    size_t n = kept < CAPACITY ? kept : CAPACITY, written = 0;
    for (size_t k = 0; k < n; k++) {
        const unsigned char *b = blocks[k];
        for (size_t i = 0; i < sizes[k]; i++) {
            if (b[i] != POISON) {
                if (written < 5)
                    fprintf(stderr, "freed_writes: block %p of %zu bytes written at offset %zu\n", (void *)b, sizes[k], i);
                written++;
                break;
            }
        }
    }
    fprintf(stderr, "freed_writes: %zu blocks kept, %zu written after free\n", n, written);
    fflush(stderr);
    return written;
}

#else

__attribute__((destructor)) static void freed_writes_end(void) {
    size_t (*report)(void) = (size_t (*)(void))dlsym(RTLD_DEFAULT, "freed_writes_report");
    if (!report) {
        fprintf(stderr, "freed_writes: freed_writes.so is not preloaded\n");
        _exit(87);
    }
    if (report()) _exit(86);
}

#endif
