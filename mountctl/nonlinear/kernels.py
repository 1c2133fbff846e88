"""Compiled CasADi kernels of the static laws, cached on disk by their structure.

A channel's law (a :class:`~mountctl.nonlinear.static_law.StaticLaw`, or any callable that
works on CasADi symbols) becomes one scalar SX function ``law(u, p) -> (l, dl/du)`` with the
exact derivative, mapped over a block of ``BLOCK`` samples. CasADi generates it to C once
and a C compiler turns it into a shared library; the library is cached on disk under
:func:`cache_dir`, named by a hash of the generated source (so by the law's structure, never by
a design's numbers, which are the input ``p``), written to a unique temporary name and moved
into place with ``os.replace`` (safe for concurrent processes), its sha256 beside it and
checked before every load (:func:`compile_function`). Without a C compiler (or with
``MOUNTCTL_NO_COMPILE=1``) the same SX function runs in CasADi's virtual machine.

Evaluation goes through CasADi's zero-copy function buffers on NumPy arrays, block by block;
``threads > 1`` maps the blocks over CasADi threads.

The library alternatives are CasADi's own virtual machine (``law_kernel(law, compiled=False)``,
the fallback above) and the law's NumPy form (:func:`mountctl.mount.laws.loss_force`, values
only, the slope a second formula). They stay the fallback and the oracle, not the path, because
the compiled kernel is measurably faster: on the Table 3 track law over 100 000 samples (this
2-core machine, best of 20) the compiled kernel gives value and slope in 4.8 ms, the CasADi
virtual machine in 27 ms, and NumPy the value alone in 6.2 ms. ``benchmarks/harmonic_balance.py``
times the whole H = 7 map with the law's kernel against its table (its "law kernels only" row).
"""

from __future__ import annotations

import atexit
import contextlib
import fcntl
import hashlib
import os
import re
import shutil
import stat
import subprocess
import tempfile
import threading
import warnings

import casadi as ca
import numpy as np

from .._atomic import process_alive
from .static_law import StaticLaw

__all__ = ["cache_dir", "compile_function"]

BLOCK = 1024  # samples per call of the compiled map
_GROUP = 16  # blocks per buffered call of a full group
_LOCK = threading.Lock()
_CFLAGS = ("-O3", "-fPIC", "-shared")
BUILDS = {"kernels": 0, "compiled": 0}  # counters, for tests: kernels built, sources compiled


def cache_dir() -> str:
    """Directory of the compiled kernels.

    ``$MOUNTCTL_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/mountctl``, else
    ``~/.cache/mountctl``. It is created with mode 0700 on first compile; a folder that
    another user owns or can write to (group or other write permission, or a symbolic link)
    is not used: the kernels then go to a private temporary folder of this process, with a
    ``UserWarning`` naming the folder and why.

    Returns
    -------
    str
        The directory (created on first compile).

    Examples
    --------
    >>> import os
    >>> cache_dir().endswith("mountctl") or "MOUNTCTL_CACHE_DIR" in os.environ
    True
    """
    env = os.environ.get("MOUNTCTL_CACHE_DIR")
    if env:
        return env
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "mountctl")


def _compiler():
    if os.environ.get("MOUNTCTL_NO_COMPILE"):
        return None
    return shutil.which(os.environ.get("CC", "gcc")) or shutil.which("cc")


_PRIVATE: list = []  # this process's private cache folder, when the shared one is unsafe
_SCHEME = "mountctl-cache-2"  # in every library's key: the digest beside it, the lock


def _unsafe(folder: str) -> str | None:
    """Why ``folder`` cannot hold libraries that this process loads, or None when it can."""
    try:
        st = os.lstat(folder)
    except OSError as exc:
        return f"it cannot be read ({exc.strerror})"
    if stat.S_ISLNK(st.st_mode):
        return "it is a symbolic link"
    if not stat.S_ISDIR(st.st_mode):
        return "it is not a folder"
    if hasattr(os, "getuid") and st.st_uid != os.getuid():
        return f"it is owned by another user (uid {st.st_uid})"
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        return f"other users can write to it (mode {stat.S_IMODE(st.st_mode):04o})"
    return None


def _folder() -> str:
    """The cache folder to use: :func:`cache_dir` (created 0700) when it is safe, else a
    private temporary folder of this process (with a warning naming the folder)."""
    folder = cache_dir()
    if _PRIVATE and _PRIVATE[0][0] == folder:
        return _PRIVATE[0][1]
    try:
        os.makedirs(folder, mode=0o700, exist_ok=True)
    except OSError:
        pass  # _unsafe names the reason
    why = _unsafe(folder)
    if why is None:
        if stat.S_IMODE(os.stat(folder).st_mode) & 0o077:
            with contextlib.suppress(OSError):  # an older cache of ours, readable by others
                os.chmod(folder, 0o700)
        return folder
    private = tempfile.mkdtemp(prefix="mountctl-cache-")
    atexit.register(shutil.rmtree, private, True)
    _PRIVATE[:] = [(folder, private)]
    warnings.warn(
        f"the compiled-kernel cache {folder} is not used: {why}; this process compiles into "
        f"the private folder {private} instead (set MOUNTCTL_CACHE_DIR to a folder of yours "
        "with mode 0700)",
        UserWarning,
        stacklevel=4,
    )
    return private


def _remove_leftovers(folder: str) -> None:
    """Remove the temporary files and folders of compiles whose process is gone."""
    for entry in os.listdir(folder):
        m = _LEFTOVER.match(entry)
        if m and not process_alive(int(m[1])):
            path = os.path.join(folder, entry)
            if os.path.isdir(path) and not os.path.islink(path):
                shutil.rmtree(path, ignore_errors=True)
            else:
                with contextlib.suppress(OSError):
                    os.remove(path)


_LEFTOVER = re.compile(r"^\.(?:gen|part|sum)-(\d+)-")


def _digest(path: str) -> str | None:
    """The sha256 of a regular file of this user, or None (missing, a link, not ours)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW)
    except OSError:
        return None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode) or (hasattr(os, "getuid") and st.st_uid != os.getuid()):
            return None
        h = hashlib.sha256()
        while chunk := os.read(fd, 1 << 20):
            h.update(chunk)
        return h.hexdigest()
    finally:
        os.close(fd)


def _verified(lib: str) -> bool | None:
    """True when ``lib`` matches the digest written beside it; None when there is neither
    (not built yet); False for a bad library (truncated, empty, replaced) or digest."""
    have_lib, have_sum = os.path.lexists(lib), os.path.lexists(lib + ".sha256")
    if not have_lib and not have_sum:
        return None
    try:
        with open(lib + ".sha256", encoding="ascii") as fh:
            expected = fh.read(200).strip()
    except (OSError, UnicodeDecodeError):
        return False
    return expected == _digest(lib)


def _write_new(folder: str, tag: str, data: bytes | None = None) -> str:
    """A new file (O_EXCL, mode 0600, a unique name with this process's id) in ``folder``."""
    fd, tmp = tempfile.mkstemp(prefix=f".{tag}-{os.getpid()}-", dir=folder)
    with os.fdopen(fd, "wb") as fh:
        if data is not None:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
    return tmp


def compile_function(fn, name: str, extra=()):
    """``fn`` (a CasADi Function) generated to C, compiled and loaded, or ``None``.

    The shared library is cached in :func:`cache_dir` under a hash of the generated source
    and the CasADi version, with its sha256 in a file beside it. A cached library is loaded
    only when its content matches that digest; a bad one (truncated, empty, replaced) is
    rebuilt with a ``UserWarning``. Compiles are serialised per library by a lock file; the
    library and its digest are written under unique temporary names (``O_EXCL``) and moved
    into place with ``os.replace``, and the temporary files of a killed compile are removed
    by the next one. A missing compiler, ``MOUNTCTL_NO_COMPILE=1`` or a failed compile
    returns ``None``.

    Parameters
    ----------
    fn : casadi.Function
        The function to compile.
    name : str
        Its name in the library (a C identifier) and the file's prefix.
    extra : sequence of casadi.Function
        More functions in the same library (e.g. ``fn.jacobian()``, which the loaded
        external then uses for its derivative).

    Returns
    -------
    casadi.Function or None
        The loaded external.
    """
    cc = _compiler()
    if cc is None:
        return None
    try:
        folder = _folder()
        _remove_leftovers(folder)
        gen_dir = tempfile.mkdtemp(prefix=f".gen-{os.getpid()}-", dir=folder)
    except OSError:
        return None
    try:
        # generated into the private directory by prefix (no chdir: threads share the cwd)
        gen = ca.CodeGenerator(f"{name}.c", {"with_header": False})
        gen.add(fn)
        for f in extra:
            gen.add(f)
        gen.generate(gen_dir + os.sep)
        source = os.path.join(gen_dir, f"{name}.c")
        with open(source, encoding="utf-8") as fh:
            src = fh.read()
        key = hashlib.sha256(
            "\n".join([_SCHEME, ca.__version__, " ".join(_CFLAGS), src]).encode()
        ).hexdigest()[:20]
        lib = os.path.join(folder, f"{name}-{key}.so")
        with _locked(os.path.join(folder, f".{name}-{key}.lock")):
            state = _verified(lib)
            if state is not True:
                if state is False:
                    warnings.warn(
                        f"the cached kernel library {lib} does not match its digest "
                        "(truncated, empty or replaced); it is not loaded and is rebuilt",
                        UserWarning,
                        stacklevel=2,
                    )
                if not _build(cc, source, lib, folder):
                    return None
        try:
            return ca.external(name, lib)
        except RuntimeError:
            return None
    finally:
        shutil.rmtree(gen_dir, ignore_errors=True)


@contextlib.contextmanager
def _locked(path: str):
    """Hold an exclusive ``flock`` on ``path`` (created 0600) for the block."""
    fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o600)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # releases the lock


def _build(cc: str, source: str, lib: str, folder: str) -> bool:
    """Compile ``source`` into ``lib`` and write its digest beside it; False on a failure."""
    part = digest = None
    try:
        for old in (lib, lib + ".sha256"):  # a bad pair goes before anything is written
            with contextlib.suppress(FileNotFoundError):
                os.remove(old)
        part = _write_new(folder, "part")
        subprocess.run([cc, *_CFLAGS, source, "-o", part, "-lm"], check=True, capture_output=True)
        os.chmod(part, 0o700)
        digest = _write_new(folder, "sum", (_digest(part) or "").encode() + b"\n")
        os.replace(part, lib)  # atomic: another process sees all of it or nothing
        part = None
        os.replace(digest, lib + ".sha256")
        digest = None
        BUILDS["compiled"] += 1
        return True
    except (OSError, subprocess.CalledProcessError):
        return False
    finally:
        for tmp in (part, digest):
            if tmp is not None:
                with contextlib.suppress(OSError):
                    os.remove(tmp)


class LawKernel:
    """A law and its slope evaluated by CasADi over NumPy arrays of samples.

    Built by :func:`law_kernel`; call ``kernel(u, params, slope=True)``.
    """

    def __init__(self, law, compiled: bool):

        u = ca.SX.sym("u")
        if isinstance(law, StaticLaw):
            p = ca.SX.sym("p", len(law.values))
            expr = law.evaluate(u, [p[i] for i in range(len(law.values))])
            tag = f"{law.fn.__name__.strip('_')}_{law.kind}"
        else:
            p = ca.SX.sym("p", 1)
            expr = law(u)
            tag = "law"
        self.n_params = p.numel()
        dexpr = ca.jacobian(expr, u)
        scalar = ca.Function("law", [u, p], [expr, dexpr])
        value = ca.Function("value", [u, p], [expr])
        self.cost = int(value.n_instructions())  # SX operations per sample of the value
        self._funcs = {}
        self.compiled = False
        for slope, f in ((True, scalar), (False, value)):
            blk = f.map("blk", "serial", BLOCK, [1], [])
            uu, pp = ca.MX.sym("u", 1, BLOCK), ca.MX.sym("p", p.numel())
            out = blk(uu, pp)
            out = list(out) if isinstance(out, list | tuple) else [out]
            flat = ca.Function(f"{tag}_{'d' if slope else 'v'}", [uu, pp], out)
            if compiled:
                name = "".join(c if c.isalnum() else "_" for c in flat.name())
                ext = compile_function(flat, name)
                if ext is not None:
                    self.compiled = True
                    flat = ext
            self._funcs[slope] = flat
        self._maps = {}
        BUILDS["kernels"] += 1

    def _buffer(self, slope: bool, threads: int):
        key = (slope, threads)
        if key not in self._maps:
            f = self._funcs[slope]
            if threads > 1:
                f = f.map("grp", "thread", _GROUP, [1], [], {"max_num_threads": threads})
            else:
                f = f.map("grp", "serial", _GROUP, [1], [])
            self._maps[key] = (f, *f.buffer())
        return self._maps[key]

    def __call__(self, u, params, slope: bool = True, threads: int = 1):
        """Law values (and slopes) at the samples ``u`` (any shape) for ``params``."""
        u = np.asarray(u, dtype=float)
        n = u.size
        total = -(-n // BLOCK) * BLOCK
        src = np.zeros(total)
        src[:n] = u.reshape(-1)
        par = np.ascontiguousarray(np.broadcast_to(np.asarray(params, float), self.n_params))
        outs = [np.empty(total) for _ in range(2 if slope else 1)]
        group = BLOCK * _GROUP
        with _LOCK:  # a buffer is one set of pointers
            for start, size, (_, buf, trigger) in self._pieces(total, group, slope, threads):
                buf.set_arg(1, memoryview(par))
                buf.set_arg(0, memoryview(src[start : start + size]))
                for j, o in enumerate(outs):
                    buf.set_res(j, memoryview(o[start : start + size]))
                trigger()
        res = [o[:n].reshape(u.shape) for o in outs]
        return tuple(res) if slope else res[0]

    def _pieces(self, total, group, slope, threads):
        """(start, size, buffer) covering ``total`` samples: full groups, then blocks."""
        start = 0
        while total - start >= group:
            yield start, group, self._buffer(slope, threads)
            start += group
        single = self._single(slope)
        while start < total:
            yield start, BLOCK, single
            start += BLOCK

    def _single(self, slope: bool):
        key = (slope, 0)
        if key not in self._maps:
            f = self._funcs[slope]
            self._maps[key] = (f, *f.buffer())
        return self._maps[key]


def law_kernel(law, compiled: bool = True) -> LawKernel:
    """The cached kernel of a law's structure (a StaticLaw) or of the law itself.

    Parameters
    ----------
    law : StaticLaw or callable
        The law; a StaticLaw's kernel serves every law of its structure.
    compiled : bool
        Use the compiled C library when a compiler is available (else CasADi's VM).

    Returns
    -------
    LawKernel
    """
    key = law.structure if isinstance(law, StaticLaw) else ("callable", law)
    with _LOCK:
        return _kernel(key, law, bool(compiled))


def law_params(law) -> np.ndarray:
    """The parameter vector a kernel of ``law`` is called with."""
    return np.asarray(law.values if isinstance(law, StaticLaw) else [0.0], dtype=float)


_CACHE: dict = {}


def _kernel(key, law, compiled):
    k = (key, compiled)
    if k not in _CACHE:
        _CACHE[k] = LawKernel(law, compiled)
    return _CACHE[k]


def clear_kernels() -> None:
    """Forget the kernels built in this process (the disk cache stays)."""
    with _LOCK:
        _CACHE.clear()
