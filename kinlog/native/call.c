/* call.c -- kinlog's compiled Python entry point to generated solvers.
 *
 * A Caller wraps one solver's FFI entry, declared in every generated header as
 *     void <fn>_ffi(size_t n, const double *const *in, double *out);
 * (n states; in[k] points to input k's n rows, row-major; out to n rows of the output struct). The
 * Caller takes the inputs as numpy arrays or sequences, by keyword or in order: a 1-D array of the
 * input's size is one state, an (N, size) array a batch of N. It checks shapes and dtypes, copies only
 * what is not already C-contiguous float64, calls the solver once (or once per thread, on a split of
 * the batch) and returns {output name: array}: each output in its shape (interface.json "shape": a
 * matrix (rows, cols) from its row-major doubles, a scalar as a float, a pose as its 4 x 4 homogeneous
 * matrix), with a leading N for a batch. Built once per Python and numpy version into the user's cache
 * by kinlog/native/__init__.py. */
#define PY_SSIZE_T_CLEAN
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <Python.h>
#include <numpy/arrayobject.h>
#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#define MAX_IO 64                   /* inputs; outputs are any number */
#define MAX_DIMS 2                  /* an output's shape: a scalar, a vector or a matrix */

/* How an output's doubles become its array: copied in their row-major order, or a pose's R (3 x 3,
 * row-major) then p spread into the 4 x 4 homogeneous [R p; 0 0 0 1]. */
enum { LAYOUT_ROW_MAJOR = 0, LAYOUT_TRANSFORM = 1 };

/* kinlog.base.errors.CallError and ShapeError (subclasses of TypeError and ValueError), set by
 * kinlog/native/__init__.py through set_errors(); the builtins until then. */
static PyObject *CallErr, *ShapeErr;

typedef void (*ffi_fn)(size_t n, const double *const *in, double *out);

typedef struct {
    PyObject_HEAD
    vectorcallfunc vectorcall;
    ffi_fn fn;
    PyObject *name;                 /* str: the solver's function name, for messages */
    Py_ssize_t n_in, n_out, out_size;
    PyObject *in_names[MAX_IO];     /* interned str */
    Py_ssize_t in_size[MAX_IO];
    PyObject **out_names;           /* n_out of each, from PyMem */
    Py_ssize_t *out_offset, *out_len;
    int *out_nd, *out_layout;       /* the shape's rank (0: a scalar) and the layout */
    npy_intp (*out_dims)[MAX_DIMS];
    PyObject *threads_name;
} Caller;

typedef struct {
    ffi_fn fn;
    size_t n;
    const double *in[MAX_IO];
    double *out;
} Chunk;

static void *run_chunk(void *arg)
{
    Chunk *c = (Chunk *)arg;
    c->fn(c->n, c->in, c->out);
    return NULL;
}

static void Caller_dealloc(Caller *self)
{
    Py_ssize_t k;
    Py_XDECREF(self->name);
    Py_XDECREF(self->threads_name);
    for (k = 0; k < self->n_in; ++k) Py_XDECREF(self->in_names[k]);
    for (k = 0; k < self->n_out; ++k) Py_XDECREF(self->out_names[k]);
    PyMem_Free(self->out_names);
    PyMem_Free(self->out_offset);
    PyMem_Free(self->out_len);
    PyMem_Free(self->out_nd);
    PyMem_Free(self->out_layout);
    PyMem_Free(self->out_dims);
    PyObject_Free(self);
}

/* The input as a C-contiguous float64 array of shape (size,) or (N, size); sets *rows (-1: one state).
 * Real dtypes of at most 64 bits are read as float64; any other (complex, object, strings, float128,
 * whose values float64 cannot hold) is refused. kinlog/api.py _as_input checks the same, in the same
 * words, for the ctypes path. */
static PyArrayObject *as_input(Caller *self, Py_ssize_t k, PyObject *obj, Py_ssize_t *rows)
{
    PyArrayObject *a, *given;
    PyArray_Descr *descr;
    Py_ssize_t size = self->in_size[k];
    if (PyArray_Check(obj)) {
        Py_INCREF(obj);
        given = (PyArrayObject *)obj;
    } else {
        given = (PyArrayObject *)PyArray_FromAny(obj, NULL, 0, 0, 0, NULL);
        if (given == NULL) {
            PyObject *type, *value, *tb;
            PyErr_Fetch(&type, &value, &tb);
            PyErr_Format(CallErr, "%U: %U must be an array of real numbers of shape (%zd,) or (N, %zd): %S",
                         self->name, self->in_names[k], size, size, value ? value : Py_None);
            Py_XDECREF(type); Py_XDECREF(value); Py_XDECREF(tb);
            return NULL;
        }
    }
    descr = PyArray_DESCR(given);
    if ((descr->kind != 'f' && descr->kind != 'i' && descr->kind != 'u' && descr->kind != 'b')
        || PyArray_ITEMSIZE(given) > 8) {
        PyErr_Format(CallErr, "%U: %U must hold real numbers (float64), not dtype %S",
                     self->name, self->in_names[k], (PyObject *)descr);
        Py_DECREF(given);
        return NULL;
    }
    if (PyArray_CheckExact((PyObject *)given) && PyArray_TYPE(given) == NPY_DOUBLE
        && PyArray_ISCARRAY_RO(given) && PyArray_ISNOTSWAPPED(given)) {
        a = given;                      /* already what the solver reads: no conversion */
    } else {
        a = (PyArrayObject *)PyArray_FROMANY((PyObject *)given, NPY_DOUBLE, 0, 0,
                                             NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED);
        Py_DECREF(given);
        if (a == NULL) return NULL;
    }
    if (PyArray_NDIM(a) == 1 && PyArray_DIM(a, 0) == size) {
        *rows = -1;
        return a;
    }
    if (PyArray_NDIM(a) == 2 && PyArray_DIM(a, 1) == size) {
        *rows = PyArray_DIM(a, 0);
        return a;
    }
    {
        PyObject *shape = PyObject_GetAttrString((PyObject *)a, "shape");
        PyErr_Format(ShapeErr, "%U: %U has shape %S, expected (%zd,) or (N, %zd)",
                     self->name, self->in_names[k], shape, size, size);
        Py_XDECREF(shape);
    }
    Py_DECREF(a);
    return NULL;
}

/* Output j of n rows of the output struct, in its shape (a leading n when rows >= 0; a float for one
 * state's scalar). New reference. */
static PyObject *shaped_output(Caller *self, Py_ssize_t j, const double *out, Py_ssize_t rows, Py_ssize_t n)
{
    npy_intp dims[MAX_DIMS + 1];
    int d, nd = 0;
    Py_ssize_t r, len = self->out_len[j], off = self->out_offset[j];
    PyArrayObject *o;
    double *dst;
    if (rows < 0 && self->out_nd[j] == 0)
        return PyFloat_FromDouble(out[off]);
    if (rows >= 0) dims[nd++] = n;
    for (d = 0; d < self->out_nd[j]; ++d) dims[nd++] = self->out_dims[j][d];
    o = (PyArrayObject *)PyArray_SimpleNew(nd, dims, NPY_DOUBLE);
    if (!o) return NULL;
    dst = (double *)PyArray_DATA(o);
    for (r = 0; r < n; ++r) {
        const double *src = out + r * self->out_size + off;
        if (self->out_layout[j] == LAYOUT_TRANSFORM) {
            double *t = dst + r * 16;
            int i;
            for (i = 0; i < 3; ++i) {
                t[4 * i] = src[3 * i]; t[4 * i + 1] = src[3 * i + 1]; t[4 * i + 2] = src[3 * i + 2];
                t[4 * i + 3] = src[9 + i];
            }
            t[12] = t[13] = t[14] = 0.0;
            t[15] = 1.0;
        } else {
            memcpy(dst + r * len, src, (size_t)len * sizeof(double));
        }
    }
    return (PyObject *)o;
}

/* threads= as a count (kinlog/api.py _threads): None is 1; an integer (not a bool) of at least 1. */
static int thread_count(Caller *self, PyObject *obj, Py_ssize_t *threads)
{
    if (obj == NULL || obj == Py_None) {
        *threads = 1;
        return 0;
    }
    if (!PyIndex_Check(obj) || PyBool_Check(obj)) {
        PyObject *tname = PyObject_GetAttrString((PyObject *)Py_TYPE(obj), "__name__");
        if (tname)
            PyErr_Format(CallErr, "%U: threads must be an integer, not %S %R", self->name, tname, obj);
        Py_XDECREF(tname);
        return -1;
    }
    *threads = PyNumber_AsSsize_t(obj, NULL);          /* a huge count is clamped, not an error */
    if (*threads == -1 && PyErr_Occurred()) return -1;
    if (*threads < 1) {
        PyErr_Format(ShapeErr, "%U: threads must be at least 1, got %zd", self->name, *threads);
        return -1;
    }
    return 0;
}

static PyObject *Caller_vectorcall(PyObject *callable, PyObject *const *args, size_t nargsf, PyObject *kwnames)
{
    Caller *self = (Caller *)callable;
    Py_ssize_t nargs = PyVectorcall_NARGS(nargsf), nkw = kwnames ? PyTuple_GET_SIZE(kwnames) : 0;
    PyObject *given[MAX_IO] = { 0 };
    PyArrayObject *arr[MAX_IO] = { 0 };
    PyObject *result = NULL, *threads_obj = NULL;
    Py_ssize_t k, j, rows = -2, threads;
    const double *in[MAX_IO];
    double *out;
    double stack_out[512];
    PyArrayObject *buffer = NULL;

    if (nargs > self->n_in) {
        PyErr_Format(CallErr, "%U takes at most %zd inputs in order, got %zd", self->name, self->n_in, nargs);
        return NULL;
    }
    for (k = 0; k < nargs; ++k) given[k] = args[k];
    for (j = 0; j < nkw; ++j) {
        PyObject *key = PyTuple_GET_ITEM(kwnames, j);
        int found = 0;
        for (k = 0; k < self->n_in; ++k) {
            if (key == self->in_names[k] || PyUnicode_Compare(key, self->in_names[k]) == 0) {
                if (given[k]) {
                    PyErr_Format(CallErr, "%U: %U given twice", self->name, key);
                    return NULL;
                }
                given[k] = args[nargs + j];
                found = 1;
                break;
            }
        }
        if (!found && (key == self->threads_name || PyUnicode_Compare(key, self->threads_name) == 0)) {
            threads_obj = args[nargs + j];
            found = 1;
        }
        if (!found) {
            PyObject *names = PyTuple_New(self->n_in);
            if (names) {
                for (k = 0; k < self->n_in; ++k) { Py_INCREF(self->in_names[k]); PyTuple_SET_ITEM(names, k, self->in_names[k]); }
                PyErr_Format(CallErr, "%U takes the inputs %R (and threads=); not %R", self->name, names, key);
                Py_DECREF(names);
            }
            return NULL;
        }
    }
    if (thread_count(self, threads_obj, &threads) < 0) return NULL;
    for (k = 0; k < self->n_in; ++k) {
        Py_ssize_t r;
        if (!given[k]) {
            PyErr_Format(CallErr, "%U needs input %U (%zd values, or (N, %zd) for a batch)",
                         self->name, self->in_names[k], self->in_size[k], self->in_size[k]);
            goto done;
        }
        arr[k] = as_input(self, k, given[k], &r);
        if (!arr[k]) goto done;
        if (rows != -2 && r != rows) {
            PyErr_Format(ShapeErr, "%U: %U has %zd rows but %U has %zd (-1: one state); all inputs are "
                         "one state or all a batch of the same N", self->name, self->in_names[k], r,
                         self->in_names[0], rows);
            goto done;
        }
        rows = r;
        in[k] = (const double *)PyArray_DATA(arr[k]);
    }
    if (rows == -2) rows = -1;                  /* a solver without inputs: one state */
    {
        Py_ssize_t n = rows < 0 ? 1 : rows;
        npy_intp dims[MAX_DIMS + 1];
        int d, nd = 0;
        /* one output that is the whole struct, as an array: the solver writes straight into it */
        int direct = self->n_out == 1 && self->out_len[0] == self->out_size
            && self->out_layout[0] == LAYOUT_ROW_MAJOR && (self->out_nd[0] > 0 || rows >= 0);
        if (rows >= 0) dims[nd++] = n;
        for (d = 0; d < self->out_nd[0] && self->n_out > 0; ++d) dims[nd++] = self->out_dims[0][d];
        if (direct) {
            buffer = (PyArrayObject *)PyArray_SimpleNew(nd, dims, NPY_DOUBLE);
            if (!buffer) goto done;
            out = (double *)PyArray_DATA(buffer);
        } else if (n * self->out_size <= (Py_ssize_t)(sizeof stack_out / sizeof stack_out[0])) {
            out = stack_out;
        } else {
            npy_intp flat = n * self->out_size;
            buffer = (PyArrayObject *)PyArray_SimpleNew(1, &flat, NPY_DOUBLE);
            if (!buffer) goto done;
            out = (double *)PyArray_DATA(buffer);
        }
        if (threads > n) threads = n;
        if (threads <= 1 || n < 2) {
            if (n > 0) {
                Py_BEGIN_ALLOW_THREADS
                self->fn((size_t)n, in, out);
                Py_END_ALLOW_THREADS
            }
        } else {
            Chunk chunks[64];
            pthread_t tid[64];
            int started[64] = { 0 };
            Py_ssize_t t, first = 0;
            if (threads > 64) threads = 64;
            for (t = 0; t < threads; ++t) {
                Py_ssize_t len = n / threads + (t < n % threads ? 1 : 0);
                chunks[t].fn = self->fn;
                chunks[t].n = (size_t)len;
                for (k = 0; k < self->n_in; ++k) chunks[t].in[k] = in[k] + first * self->in_size[k];
                chunks[t].out = out + first * self->out_size;
                first += len;
            }
            Py_BEGIN_ALLOW_THREADS
            for (t = 1; t < threads; ++t)
                started[t] = pthread_create(&tid[t], NULL, run_chunk, &chunks[t]) == 0;
            run_chunk(&chunks[0]);
            for (t = 1; t < threads; ++t) {
                if (started[t]) pthread_join(tid[t], NULL);
                else { run_chunk(&chunks[t]); }
            }
            Py_END_ALLOW_THREADS
        }
        result = PyDict_New();
        if (!result) goto done;
        if (direct) {
            if (PyDict_SetItem(result, self->out_names[0], (PyObject *)buffer) < 0) { Py_CLEAR(result); goto done; }
        } else {
            for (j = 0; j < self->n_out; ++j) {
                PyObject *o = shaped_output(self, j, out, rows, n);
                if (!o) { Py_CLEAR(result); goto done; }
                if (PyDict_SetItem(result, self->out_names[j], o) < 0) { Py_DECREF(o); Py_CLEAR(result); goto done; }
                Py_DECREF(o);
            }
        }
    }
done:
    for (k = 0; k < self->n_in; ++k) Py_XDECREF(arr[k]);
    Py_XDECREF(buffer);
    return result;
}

static PyObject *Caller_call(PyObject *self, PyObject *args, PyObject *kwargs)
{
    return PyVectorcall_Call(self, args, kwargs);
}

static PyTypeObject CallerType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "kinlog_native.Caller",
    .tp_basicsize = sizeof(Caller),
    .tp_dealloc = (destructor)Caller_dealloc,
    .tp_vectorcall_offset = offsetof(Caller, vectorcall),
    .tp_call = Caller_call,
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_HAVE_VECTORCALL,
    .tp_doc = "A compiled solver's Python entry point: call(**inputs, threads=1) -> {output: array}",
};

/* caller(address, name, ((input, size), ...), ((output, offset, size, shape, layout), ...), out_size):
 * shape a tuple of at most MAX_DIMS ints whose product is size (a pose's transform: (4, 4) of 12). */
static PyObject *make_caller(PyObject *mod, PyObject *args)
{
    unsigned long long address;
    PyObject *name, *inputs, *outputs;
    Py_ssize_t out_size, k;
    Caller *c;
    (void)mod;
    if (!PyArg_ParseTuple(args, "KUO!O!n", &address, &name, &PyTuple_Type, &inputs, &PyTuple_Type, &outputs, &out_size))
        return NULL;
    if (PyTuple_GET_SIZE(inputs) > MAX_IO) {
        PyErr_Format(ShapeErr, "%U: more than %d inputs", name, MAX_IO);
        return NULL;
    }
    c = PyObject_New(Caller, &CallerType);
    if (!c) return NULL;
    c->vectorcall = Caller_vectorcall;
    c->fn = (ffi_fn)(uintptr_t)address;
    Py_INCREF(name);
    c->name = name;
    c->n_in = c->n_out = 0;
    c->out_names = PyMem_Calloc((size_t)PyTuple_GET_SIZE(outputs) + 1, sizeof(PyObject *));
    c->out_offset = PyMem_Calloc((size_t)PyTuple_GET_SIZE(outputs) + 1, sizeof(Py_ssize_t));
    c->out_len = PyMem_Calloc((size_t)PyTuple_GET_SIZE(outputs) + 1, sizeof(Py_ssize_t));
    c->out_nd = PyMem_Calloc((size_t)PyTuple_GET_SIZE(outputs) + 1, sizeof(int));
    c->out_layout = PyMem_Calloc((size_t)PyTuple_GET_SIZE(outputs) + 1, sizeof(int));
    c->out_dims = PyMem_Calloc((size_t)PyTuple_GET_SIZE(outputs) + 1, sizeof *c->out_dims);
    c->out_size = out_size;
    c->threads_name = PyUnicode_InternFromString("threads");
    if (!c->out_names || !c->out_offset || !c->out_len || !c->out_nd || !c->out_layout || !c->out_dims
        || !c->threads_name) {
        Py_DECREF(c);
        return PyErr_NoMemory();
    }
    for (k = 0; k < PyTuple_GET_SIZE(inputs); ++k) {
        PyObject *nm;
        if (!PyArg_ParseTuple(PyTuple_GET_ITEM(inputs, k), "Un", &nm, &c->in_size[k])) { Py_DECREF(c); return NULL; }
        Py_INCREF(nm);
        PyUnicode_InternInPlace(&nm);
        c->in_names[k] = nm;
        c->n_in = k + 1;
    }
    for (k = 0; k < PyTuple_GET_SIZE(outputs); ++k) {
        PyObject *nm, *shape;
        Py_ssize_t d, elements = 1;
        if (!PyArg_ParseTuple(PyTuple_GET_ITEM(outputs, k), "UnnO!i", &nm, &c->out_offset[k], &c->out_len[k],
                              &PyTuple_Type, &shape, &c->out_layout[k])) { Py_DECREF(c); return NULL; }
        Py_INCREF(nm);
        c->out_names[k] = nm;
        c->n_out = k + 1;
        if (PyTuple_GET_SIZE(shape) > MAX_DIMS) {
            PyErr_Format(ShapeErr, "%U: output %U has more than %d dimensions", name, nm, MAX_DIMS);
            Py_DECREF(c);
            return NULL;
        }
        c->out_nd[k] = (int)PyTuple_GET_SIZE(shape);
        for (d = 0; d < c->out_nd[k]; ++d) {
            c->out_dims[k][d] = PyLong_AsSsize_t(PyTuple_GET_ITEM(shape, d));
            if (c->out_dims[k][d] < 0) {
                if (!PyErr_Occurred()) PyErr_Format(ShapeErr, "%U: output %U has a negative dimension", name, nm);
                Py_DECREF(c);
                return NULL;
            }
            elements *= c->out_dims[k][d];
        }
        if (c->out_layout[k] == LAYOUT_TRANSFORM ? c->out_len[k] != 12 || elements != 16
                                                 : c->out_layout[k] != LAYOUT_ROW_MAJOR || elements != c->out_len[k]) {
            PyErr_Format(ShapeErr, "%U: output %U of %zd doubles cannot have shape %R", name, nm, c->out_len[k], shape);
            Py_DECREF(c);
            return NULL;
        }
    }
    return (PyObject *)c;
}

static PyObject *set_errors(PyObject *mod, PyObject *args)
{
    PyObject *call, *shape;
    (void)mod;
    if (!PyArg_ParseTuple(args, "OO", &call, &shape)) return NULL;
    Py_INCREF(call);
    Py_INCREF(shape);
    Py_XSETREF(CallErr, call);
    Py_XSETREF(ShapeErr, shape);
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    { "set_errors", set_errors, METH_VARARGS, "set_errors(call_error, shape_error): the exception types raised" },
    { "caller", make_caller, METH_VARARGS, "caller(address, name, inputs, outputs, out_size) -> Caller" },
    { NULL, NULL, 0, NULL },
};

static struct PyModuleDef module = { PyModuleDef_HEAD_INIT, "kinlog_native", NULL, -1, methods, NULL, NULL, NULL, NULL };

PyMODINIT_FUNC PyInit_kinlog_native(void)
{
    PyObject *m;
    import_array();
    if (!CallErr) { Py_INCREF(PyExc_TypeError); CallErr = PyExc_TypeError; }
    if (!ShapeErr) { Py_INCREF(PyExc_ValueError); ShapeErr = PyExc_ValueError; }
    if (PyType_Ready(&CallerType) < 0) return NULL;
    m = PyModule_Create(&module);
    return m;
}
