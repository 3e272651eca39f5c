/*
 * silhouette.tree's search (silhouette_tree.h; the node test, the
 * rounding bound and how this differs from Sander et al. 2000, section 4,
 * are in silhouette_tree.c's first comment): the tasks' depth-first walks
 * with their FIFO of prefetched pairs, the edge tests, and the second
 * thread that shares the tasks. Compiled, like silhouette.c, without
 * fused multiply-adds (CMakeLists.txt), so that edge_test's signs are
 * npr_sil_test_d's bit for bit.
 */
#include "silhouette_tree.h"
#include "silhouette_tree_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

/* EPS (|q|_1 + R) of the file's comment, scaled as node_skipped's LB and
 * UB are (by TRIG_SCALE |A|), bounded for every node at once:
 * |q|_1 <= |x|_1 + |o|_1. */
static double frame_margin(const npr_sil_tree *t, const npr_sil_view *v)
{
    double x1 = fabs(v->eye[0]) + fabs(v->eye[1]) + fabs(v->eye[2]);
    return EPS * AXIS_NORM_MAX * TRIG_SCALE *
           (x1 + (v->ortho ? 0.0 : t->r)) * (1.0 + 1e-6);
}

#if defined(__GNUC__)
#define PREFETCH(p) __builtin_prefetch(p)
#else
#define PREFETCH(p) ((void)(p))
#endif

/* The walk is depth first, but keeps up to LAG sibling pairs asked for
 * from memory before it tests them: memory latency, not arithmetic,
 * bounds the search. Past STACK_SOFT pending pairs it takes the newest
 * at once, a plain depth-first step, which grows the stack by at most one
 * per level of the tree (and the tree has fewer than MAX_DEPTH): so
 * STACK_CAP is never passed. The second pass asks for the leaf_edge of
 * the candidate AHEAD. */
#define LAG 16
#define STACK_SOFT 256
#define STACK_CAP (STACK_SOFT + 2 * MAX_DEPTH + 2)
#define AHEAD 16

/* With GCC or Clang the two siblings are tested in one pass of two-wide
 * vectors; the scalar loop below is the same arithmetic (and is what
 * NPR_SIL_TREE_SCALAR builds, to test it). */
#if defined(__GNUC__) && !defined(NPR_SIL_TREE_SCALAR)
typedef double v2d __attribute__((vector_size(16)));
typedef float v2f __attribute__((vector_size(8)));
typedef int16_t v2s __attribute__((vector_size(4)));
typedef uint16_t v2u __attribute__((vector_size(4)));
typedef int64_t v2l __attribute__((vector_size(16)));

static v2d v2d_f(const float *x)
{
    v2f v;
    memcpy(&v, x, sizeof v);
    return __builtin_convertvector(v, v2d);
}

static v2d v2d_s(const int16_t *x)
{
    v2s v;
    memcpy(&v, x, sizeof v);
    return __builtin_convertvector(v, v2d);
}

static v2d v2d_u(const uint16_t *x)
{
    v2u v;
    memcpy(&v, x, sizeof v);
    return __builtin_convertvector(v, v2d);
}

/* Bit c set when node c of the pair is skipped: every face below it is
 * strictly on one side of the eye, by the margin of the file's comment
 * (frame_margin). persp is 0 under an orthographic view (o and dt drop
 * out), else 1. The comparison is squared, z > sin_a rho as z^2 >
 * sin_a^2 rho^2 for z > 0, which moves the bound by a relative 6 u at
 * most. A node without cones (cos_a 0, o and dt 0) gets z = -margin: it
 * is never skipped. */
static unsigned pair_skipped(const pair *p, const double e[3], double persp,
                             double margin)
{
    v2d q0 = e[0] - persp * v2d_f(p->ox);
    v2d q1 = e[1] - persp * v2d_f(p->oy);
    v2d q2 = e[2] - persp * v2d_f(p->oz);
    v2d dt = persp * v2d_f(p->dt);
    v2d a0 = v2d_s(p->ax), a1 = v2d_s(p->ay), a2 = v2d_s(p->az);
    v2d cs = v2d_u(p->cos_a), sn = v2d_u(p->sin_a);
    v2d h = q0 * a0 + q1 * a1 + q2 * a2;
    v2d x0 = q1 * a2 - q2 * a1;
    v2d x1 = q2 * a0 - q0 * a2;
    v2d x2 = q0 * a1 - q1 * a0;
    v2d front = h * cs - margin, back = (dt - h) * cs - margin;
    v2l pick = front > back;
    v2d z = (v2d)((pick & (v2l)front) | (~pick & (v2l)back));
    v2l yes = (z > 0.0) & (z * z > sn * sn * (x0 * x0 + x1 * x1 + x2 * x2));
    return (unsigned)(yes[0] & 1) | (unsigned)(yes[1] & 2);
}
#else
static unsigned pair_skipped(const pair *p, const double e[3], double persp,
                             double margin)
{
    unsigned yes = 0;
    for (int c = 0; c < 2; c++) {
        double q0 = e[0] - persp * p->ox[c], q1 = e[1] - persp * p->oy[c];
        double q2 = e[2] - persp * p->oz[c], dt = persp * p->dt[c];
        double a0 = p->ax[c], a1 = p->ay[c], a2 = p->az[c];
        double cs = p->cos_a[c], sn = p->sin_a[c];
        double h = q0 * a0 + q1 * a1 + q2 * a2;
        double x0 = q1 * a2 - q2 * a1;
        double x1 = q2 * a0 - q0 * a2;
        double x2 = q0 * a1 - q1 * a0;
        double front = h * cs - margin, back = (dt - h) * cs - margin;
        double z = front > back ? front : back;
        if (z > 0.0 && z * z > sn * sn * (x0 * x0 + x1 * x1 + x2 * x2))
            yes |= 1u << c;
    }
    return yes;
}
#endif

/* npr_sil_test_d on the edge x copies, operation for operation: 1 when
 * its faces' signs differ or one is 0. */
static int edge_test(const leaf_edge *x, const npr_sil_view *v)
{
    double d[3];
    for (int k = 0; k < 3; k++)
        d[k] = v->ortho ? v->eye[k] : v->eye[k] - (double)x->p[k];
    double a = d[0] * x->n0[0] + d[1] * x->n0[1] + d[2] * x->n0[2];
    double b = d[0] * x->n1[0] + d[1] * x->n1[1] + d[2] * x->n1[2];
    int s0 = (a > 0.0) - (a < 0.0), s1 = (b > 0.0) - (b < 0.0);
    return s0 * s1 <= 0;
}

/* Tests the nodes of the sibling pair at p that `mask` names (bit c for
 * node c): pushes the pairs below nodes that are not skipped, appends the
 * leaf_edge indices of leaves that are not. */
static void visit_pair(const npr_sil_tree *t, const npr_sil_view *v,
                       double persp, double margin, uint32_t p,
                       unsigned mask, uint32_t *stack, uint32_t *sp,
                       uint32_t *out, uint32_t *cand)
{
    const pair *pr = &t->pairs[p];
    unsigned skipped = pair_skipped(pr, v->eye, persp, margin);
    for (int c = 0; c < 2; c++) {
        if ((skipped & (1u << c)) || !(mask & (1u << c)))
            continue;
        if (pr->count[c] == INNER) {
            NPR_CHECK(*sp < STACK_CAP, "traversal stack full (%d)", STACK_CAP);
            stack[(*sp)++] = pr->link[c];
        } else {
            for (uint32_t j = 0; j < pr->count[c]; j++)
                out[*cand + j] = pr->link[c] + j;
            *cand += pr->count[c];
        }
    }
}

/* One find: what every task reads, and what each writes of its own. */
typedef struct job {
    const npr_sil_tree *t;
    const npr_sil_view *v;
    uint32_t *out;
    double margin, persp;
    uint32_t cand[TASKS_MAX];  /* task k's candidates */
    uint32_t found[TASKS_MAX]; /* its silhouette edges, at out[off] on */
} job;

/* Task k: the subtree's leaves that are not skipped, depth first with
 * the FIFO of prefetched pairs, their leaf_edge indices into out[] from
 * the task's offset on; then npr_sil_test_d's test on each, the edges
 * found kept in place at the front of the slice. */
static void run_task(job *j, uint32_t k)
{
    const npr_sil_tree *t = j->t;
    const npr_sil_view *v = j->v;
    const task *tk = &t->tasks[k];
    uint32_t *out = j->out + tk->off, cand = 0;
    uint32_t stack[STACK_CAP], sp = 0;
    uint32_t fifo[LAG], head = 0, len = 0;
    visit_pair(t, v, j->persp, j->margin, tk->pair, 1u << tk->child, stack,
               &sp, out, &cand);
    for (;;) {
        uint32_t p;
        if (sp > STACK_SOFT) {
            p = stack[--sp];
        } else {
            while (len < LAG && sp > 0) {
                uint32_t q = stack[--sp];
                PREFETCH(&t->pairs[q]);
                fifo[(head + len++) % LAG] = q;
            }
            if (len == 0)
                break;
            p = fifo[head];
            head = (head + 1) % LAG;
            len--;
        }
        visit_pair(t, v, j->persp, j->margin, p, 3u, stack, &sp, out,
                   &cand);
    }
    uint32_t n = 0;
    for (uint32_t i = 0; i < cand; i++) {
        if (i + AHEAD < cand)
            PREFETCH(&t->edges[out[i + AHEAD]]);
        const leaf_edge *x = &t->edges[out[i]];
        if (edge_test(x, v))
            out[n++] = x->edge;
    }
    j->cand[k] = cand;
    j->found[k] = n;
}

/* Takes tasks of generation gen from w->next and runs them until none is
 * left; a claim fails once the generation has moved on, so a thread that
 * comes late to a find never touches the next one's job. */
static void take_tasks(worker *w, job *j, uint32_t gen, uint32_t tasks)
{
    for (;;) {
        uint64_t cur = atomic_load_explicit(&w->next, memory_order_relaxed);
        do {
            if ((uint32_t)(cur >> 32) != gen || (uint32_t)cur >= tasks)
                return;
        } while (!atomic_compare_exchange_weak_explicit(
            &w->next, &cur, cur + 1, memory_order_acquire,
            memory_order_relaxed));
        run_task(j, (uint32_t)cur);
        atomic_fetch_add_explicit(&w->done, 1, memory_order_release);
    }
}

/* The second thread: sleeps on the condition variable until a find
 * publishes a new generation, then takes that find's tasks. */
static void *worker_main(void *arg)
{
    npr_sil_tree *t = arg;
    worker *w = t->w;
    uint32_t seen = 0;
    pthread_mutex_lock(&w->mu);
    for (;;) {
        while (w->gen == seen && !w->quit)
            pthread_cond_wait(&w->cv, &w->mu);
        if (w->quit)
            break;
        seen = w->gen;
        job *j = w->job;
        pthread_mutex_unlock(&w->mu);
        take_tasks(w, j, seen, t->task_count);
        pthread_mutex_lock(&w->mu);
    }
    pthread_mutex_unlock(&w->mu);
    return NULL;
}

void npr_sil_tree_worker_start(npr_sil_tree *t)
{
    worker *w = calloc(1, sizeof *w);
    if (!w)
        return;
    atomic_init(&w->next, 0);
    atomic_init(&w->done, 0);
    if (pthread_mutex_init(&w->mu, NULL) != 0) {
        free(w);
        return;
    }
    if (pthread_cond_init(&w->cv, NULL) != 0) {
        pthread_mutex_destroy(&w->mu);
        free(w);
        return;
    }
    t->w = w;
    if (pthread_create(&w->thread, NULL, worker_main, t) != 0) {
        pthread_cond_destroy(&w->cv);
        pthread_mutex_destroy(&w->mu);
        free(w);
        t->w = NULL;
    }
}

void npr_sil_tree_worker_stop(npr_sil_tree *t)
{
    worker *w = t->w;
    if (!w)
        return;
    pthread_mutex_lock(&w->mu);
    w->quit = 1;
    pthread_mutex_unlock(&w->mu);
    pthread_cond_signal(&w->cv);
    pthread_join(w->thread, NULL);
    pthread_cond_destroy(&w->cv);
    pthread_mutex_destroy(&w->mu);
    free(w);
    t->w = NULL;
}

#if defined(__x86_64__) || defined(__i386__)
#define CPU_RELAX() __builtin_ia32_pause()
#else
#define CPU_RELAX() ((void)0)
#endif

void npr_sil_tree_set_threads(npr_sil_tree *t, int threads)
{
    NPR_CHECK(t && (threads == 1 || threads == 2),
              "npr_sil_tree_set_threads takes 1 or 2 threads, not %d",
              threads);
    t->threads = threads;
}

uint32_t npr_sil_tree_find(const npr_sil_tree *t, const npr_sil_view *v,
                           uint32_t *out, uint32_t *tested)
{
    job j = {.t = t, .v = v, .out = out, .margin = frame_margin(t, v),
             .persp = v->ortho ? 0.0 : 1.0};
    uint32_t tasks = t->task_count;
    worker *w = t->w;
    if (tasks > 1 && w && t->threads == 2) {
        /* Publish the job under the mutex (the worker reads it there with
         * the generation), start the worker, and take tasks alongside. */
        pthread_mutex_lock(&w->mu);
        uint32_t gen = ++w->gen;
        w->job = &j;
        atomic_store_explicit(&w->done, 0, memory_order_relaxed);
        atomic_store_explicit(&w->next, (uint64_t)gen << 32,
                              memory_order_relaxed);
        pthread_mutex_unlock(&w->mu);
        pthread_cond_signal(&w->cv);
        take_tasks(w, &j, gen, tasks);
        /* The worker's last task is short; it is not worth a sleep. */
        while (atomic_load_explicit(&w->done, memory_order_acquire) < tasks)
            CPU_RELAX();
    } else {
        for (uint32_t k = 0; k < tasks; k++)
            run_task(&j, k);
    }
    /* The slices' silhouette edges, one after another in task order: the
     * list does not depend on which thread ran which task. */
    uint32_t n = 0, cand = 0;
    for (uint32_t k = 0; k < tasks; k++) {
        memmove(&out[n], &out[t->tasks[k].off],
                (size_t)j.found[k] * sizeof *out);
        n += j.found[k];
        cand += j.cand[k];
    }
    if (tested)
        *tested = cand;
    return n;
}
