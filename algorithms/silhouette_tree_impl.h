/*
 * silhouette.tree's private layout, shared by its builder
 * (silhouette_tree.c, whose first comment states the node test and the
 * rounding bound these constants serve) and its search
 * (silhouette_tree_find.c). Nothing outside those two files includes it.
 */
#ifndef NPR_SILHOUETTE_TREE_IMPL_H
#define NPR_SILHOUETTE_TREE_IMPL_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>

#include "silhouette_tree.h"

/* The relative margin of a skip; see the bound above. */
#define EPS 1e-9
/* The axis is stored as int16 (AXIS_SCALE times the unit vector), cos and
 * sin as uint16 in units of 1 / TRIG_SCALE. */
#define AXIS_SCALE 32767.0
#define AXIS_NORM_MAX 32768.0 /* >= |A| after rounding */
#define TRIG_SCALE 65535.0
/* node.count of an inner node. */
#define INNER UINT16_MAX
/* Enough for any tree of median splits on 2^32 runs. */
#define MAX_DEPTH 64
/* The search is cut into at most TASKS_MAX subtrees (tasks), the largest
 * split in two while it has at least 2 TASK_MIN_EDGES edges: bumpy-1m's
 * 1.5 million edges make 32 tasks, bumpy-100k's 150,000 make 8, and a
 * tree under 32,768 edges is one task, searched on the calling thread
 * alone (a wake-up costs more than its search). Two
 * threads take tasks as they finish them, so 32 for 2 balances the
 * silhouette, not the edges. */
#define TASKS_MAX 32
#define TASK_MIN_EDGES 16384u


/* What npr_sil_test_d reads of one edge of the tree: one cache line. */
typedef struct leaf_edge {
    double n0[3]; /* normals_d of its first face */
    double n1[3]; /* of its second, negated on a FLIPPED edge */
    float p[3];   /* its v0, as the mesh holds it */
    uint32_t edge;
} leaf_edge;
_Static_assert(sizeof(leaf_edge) == 64, "a leaf edge is one cache line");

/* Two siblings as the search reads them, member by member so that both
 * are tested at once: 64 bytes, one cache line (the array is aligned). */
typedef struct pair {
    float ox[2], oy[2], oz[2], dt[2];
    int16_t ax[2], ay[2], az[2];
    uint16_t cos_a[2], sin_a[2];
    uint16_t count[2];
    uint32_t link[2]; /* leaf: its first leaf_edge; inner: the pair
                         below */
} pair;
_Static_assert(sizeof(pair) == 64, "a pair is one cache line");

/* The subtree under node `child` of pair `pair`; the task writes its
 * candidates to out[off] on, off being the edges of the tasks before it,
 * so that no task can reach the next one's slice. */
typedef struct task {
    uint32_t pair, child, edges, off;
} task;

struct job;

/* The second thread and its handoff. gen, quit and job are the mutex's;
 * next is (generation << 32) | the next task to take, done the tasks
 * finished in this generation. */
typedef struct worker {
    pthread_t thread;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    uint32_t gen;
    int quit;
    struct job *job;
    _Atomic uint64_t next;
    _Atomic uint32_t done;
} worker;

struct npr_sil_tree {
    const npr_sil_mesh *s;
    pair *pairs;         /* pairs[0] holds the root and an empty leaf */
    leaf_edge *edges;    /* the leaves' edges, leaf after leaf */
    uint32_t node_count, edge_count;
    double r;            /* >= R + |o|_1 in every node (R: |p - o| +
                            |dt| there), for the margin */
    task tasks[TASKS_MAX];
    uint32_t task_count;
    int threads;         /* 1 or 2 (npr_sil_tree_set_threads) */
    worker *w;           /* NULL: one task, or no thread could start */
};

/* The tree's second thread: started by npr_sil_tree_create for a tree of
 * more than one task (t->w stays NULL if it cannot start), stopped and
 * joined by npr_sil_tree_destroy. */
void npr_sil_tree_worker_start(npr_sil_tree *t);
void npr_sil_tree_worker_stop(npr_sil_tree *t);

#endif
