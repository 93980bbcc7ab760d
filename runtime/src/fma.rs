//! `a * b + c` for generated code, and the choice of CPU path that decides
//! whether it is one fused instruction.
//!
//! The generated dynamics are chains of products and sums. On a CPU with FMA
//! (x86-64 since Haswell and Piledriver, every aarch64) fusing them halves the
//! instructions and the latency of each chain; AVX's three-operand encoding
//! also saves the register copies that SSE2's two-operand form needs.
//!
//! Each generated function body is generic over `const F: bool` and calls
//! [`mul_add::<F>`](mul_add): exactly `a * b + c` when `F` is false (the
//! expression graph's rounding), one fused step when true. Which one runs:
//!
//! | build | path |
//! |---|---|
//! | targets FMA ([`FUSED`]: `-C target-cpu=native` on such a CPU, aarch64) | fused, chosen at compile time |
//! | x86-64 without FMA in the target (the default) | fused, compiled for AVX2 and FMA, if [`detected`] says the CPU has them (and [`force_plain`] was not asked for); else plain |
//! | any other | plain |
//!
//! So a default build gets the fast path on the machines that have it, and
//! rounds as the graph does on those that do not. [`fused`] says which path
//! this process takes; a fused step rounds once instead of twice, so results
//! of the two paths differ by rounding (within 1e-12 relative on every
//! bundled robot, `tests/paths.rs`).

use core::sync::atomic::{AtomicBool, AtomicU8, Ordering};

/// Whether this build targets FMA, so that generated code fuses without a
/// run-time check (every aarch64; x86-64 when built for it, e.g.
/// `-C target-cpu=native`).
pub const FUSED: bool = cfg!(any(target_feature = "fma", target_arch = "aarch64"));

/// `a * b + c`: one rounding when `F` (the generated code's fused path), two
/// otherwise.
///
/// Called with `F` only on the paths where the CPU has FMA: elsewhere the
/// fused form would be a slow software routine.
///
/// ```
/// use projdyn::fma::mul_add;
/// assert_eq!(mul_add::<false>(2.0, 3.0, 1.0), 7.0);
/// // 0.1 * 10 rounds to exactly 1 unfused; fused, the product's error survives.
/// assert_eq!(mul_add::<false>(0.1, 10.0, -1.0), 0.0);
/// assert_eq!(mul_add::<true>(0.1, 10.0, -1.0), 5.551115123125783e-17);
/// ```
#[inline(always)]
#[must_use]
pub fn mul_add<const F: bool>(a: f64, b: f64, c: f64) -> f64 {
    if F {
        nalgebra::ComplexField::mul_add(a, b, c)
    } else {
        a * b + c
    }
}

/// Runs a generated function's body on this process's CPU path: `fused_body`
/// (the body with `F = true`) compiled for AVX2 and FMA when [`fused`] says
/// this CPU has them and the build does not target FMA already; else the
/// body of [`FUSED`]'s path: `dispatch(|| body::<false>(q), || body::<true>(q))`.
/// Generated code takes [`run`] instead, whose body is inlined into the
/// AVX2 and FMA copy however long it is (a long closure is not).
///
/// ```
/// use projdyn::fma::{dispatch, mul_add};
/// let (a, b, c) = (0.1, 10.0, -1.0);
/// let r = dispatch(|| mul_add::<false>(a, b, c), || mul_add::<true>(a, b, c));
/// assert!(r == 0.0 || r == 5.551115123125783e-17);
/// ```
#[inline(always)]
pub fn dispatch<T>(plain: impl FnOnce() -> T, fused_body: impl FnOnce() -> T) -> T {
    #[cfg(all(target_arch = "x86_64", not(target_feature = "fma")))]
    if fused() {
        // SAFETY: `fused()` found AVX2 and FMA on this CPU, with the OS
        // saving their registers: what `with_avx2_fma` is compiled for.
        #[allow(unsafe_code)]
        return unsafe { with_avx2_fma(fused_body) };
    }
    if FUSED {
        fused_body()
    } else {
        plain()
    }
}

/// A generated function's body as a type: `run::<F>` is the body with its
/// multiply-adds fused when `F`. What [`run`] takes, for every generated
/// body, in place of a closure LLVM may not inline into the AVX2 and FMA
/// copy: a closure holding a body of thousands of operations is left out
/// of line, compiled without FMA, and every fused step becomes a call of
/// libm's `fma`; `Body::run`, a static `#[inline(always)]` call, is inlined
/// there whatever its length.
pub trait Body<A> {
    /// What the body returns.
    type Output;
    /// The body on the path `F` (fused when true), `path` the proof that
    /// this process takes it (what [`crate::lanes::Lanes`] need).
    fn run<const F: bool>(arguments: A, path: Path<F>) -> Self::Output;
}

/// Proof that the CPU path `F` runs here: a `Path<true>` exists only where
/// the fused path does ([`run`] makes it: on x86-64, where AVX2 and FMA are
/// present), so code holding one may use their instructions
/// ([`crate::lanes`]). A `Path<false>` anyone may make.
#[derive(Clone, Copy, Debug)]
pub struct Path<const F: bool>(());

impl Path<false> {
    /// The plain path, which every CPU has.
    #[must_use]
    pub const fn plain() -> Self {
        Path(())
    }
}

impl Path<true> {
    /// The fused path, if this process takes it ([`fused`]).
    #[must_use]
    pub fn fused() -> Option<Self> {
        fused().then_some(Path(()))
    }
}

/// [`dispatch`] for a [`Body`]: `B::run::<true>` compiled for AVX2 and FMA
/// where [`fused`] says so, `B::run::<FUSED>` elsewhere.
///
/// ```
/// use projdyn::fma::{mul_add, run, Body, Path};
/// struct Fma3;
/// impl Body<(f64, f64, f64)> for Fma3 {
///     type Output = f64;
///     #[inline(always)]
///     fn run<const F: bool>((a, b, c): (f64, f64, f64), _: Path<F>) -> f64 {
///         mul_add::<F>(a, b, c)
///     }
/// }
/// let r = run::<Fma3, _>((0.1, 10.0, -1.0));
/// assert!(r == 0.0 || r == 5.551115123125783e-17);
/// ```
#[inline(always)]
pub fn run<B: Body<A>, A>(arguments: A) -> B::Output {
    #[cfg(all(target_arch = "x86_64", not(target_feature = "fma")))]
    if fused() {
        // SAFETY: `fused()` found AVX2 and FMA on this CPU, with the OS
        // saving their registers: what `run_with_avx2_fma` is compiled for.
        #[allow(unsafe_code)]
        return unsafe { run_with_avx2_fma::<B, A>(arguments) };
    }
    if FUSED {
        B::run::<true>(arguments, Path(()))
    } else {
        B::run::<false>(arguments, Path(()))
    }
}

/// `B::run::<true>` in a function compiled for AVX2 and FMA; the body, an
/// `#[inline(always)]` static call, is inlined here and compiled for them.
#[cfg(all(target_arch = "x86_64", not(target_feature = "fma")))]
#[target_feature(enable = "avx2,fma")]
fn run_with_avx2_fma<B: Body<A>, A>(arguments: A) -> B::Output {
    B::run::<true>(arguments, Path(()))
}

/// Calls `body` in a function compiled for AVX2 and FMA, so that the body,
/// inlined here, is compiled for them too (its `mul_add::<true>` one
/// `vfmadd` instruction each).
#[cfg(all(target_arch = "x86_64", not(target_feature = "fma")))]
#[target_feature(enable = "avx2,fma")]
fn with_avx2_fma<T>(body: impl FnOnce() -> T) -> T {
    body()
}

/// Whether generated code takes its fused path in this process, now:
/// [`FUSED`], or the CPU has AVX2 and FMA ([`detected`]) and
/// [`force_plain`] has not been asked for.
#[must_use]
#[inline]
pub fn fused() -> bool {
    FUSED || (!PLAIN.load(Ordering::Relaxed) && detected())
}

static PLAIN: AtomicBool = AtomicBool::new(false);

/// Makes the generated functions of this process take the plain path
/// (`true`), with results identical on every x86-64 machine, or lets them take
/// the fused one where [`detected`] (`false`, the default). Builds that target
/// FMA ([`FUSED`]) have only the fused path, and ignore this.
pub fn force_plain(plain: bool) {
    PLAIN.store(plain, Ordering::Relaxed);
}

/// Whether the CPU has AVX2 and FMA and the operating system saves the AVX
/// registers: the condition for the fused path of an x86-64 build that does
/// not target FMA. Asked of the CPU once, then cached; false on other
/// architectures.
#[must_use]
#[inline]
pub fn detected() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        const UNKNOWN: u8 = 0;
        const ABSENT: u8 = 1;
        const PRESENT: u8 = 2;
        static STATE: AtomicU8 = AtomicU8::new(UNKNOWN);
        match STATE.load(Ordering::Relaxed) {
            PRESENT => true,
            ABSENT => false,
            _ => {
                let present = x86::has_avx2_and_fma();
                STATE.store(if present { PRESENT } else { ABSENT }, Ordering::Relaxed);
                present
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use core::arch::x86_64::{__cpuid, __cpuid_count, _xgetbv};

    /// CPUID leaf 1 ECX and leaf 7 EBX bits (Intel SDM vol. 2A, CPUID).
    const FMA: u32 = 1 << 12;
    const OSXSAVE: u32 = 1 << 27;
    const AVX: u32 = 1 << 28;
    const AVX2: u32 = 1 << 5;
    /// XCR0 bits: the OS saves the SSE (1) and AVX (2) register state.
    const XMM_YMM_STATE: u64 = 0b110;

    pub fn has_avx2_and_fma() -> bool {
        let leaf1 = __cpuid(1);
        let wanted = FMA | OSXSAVE | AVX;
        if leaf1.ecx & wanted != wanted || __cpuid(0).eax < 7 {
            return false;
        }
        // SAFETY: OSXSAVE is set, so XGETBV exists and the OS enabled it.
        #[allow(unsafe_code)]
        let xcr0 = unsafe { xgetbv() };
        xcr0 & XMM_YMM_STATE == XMM_YMM_STATE && __cpuid_count(7, 0).ebx & AVX2 != 0
    }

    #[target_feature(enable = "xsave")]
    fn xgetbv() -> u64 {
        // SAFETY: this function's `xsave` feature is the intrinsic's condition.
        #[allow(unsafe_code)]
        unsafe {
            _xgetbv(0)
        }
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;

    // One test, since `force_plain` is process-wide.
    #[test]
    fn detection_agrees_with_std_and_force_plain_switches_the_path() {
        #[cfg(target_arch = "x86_64")]
        assert_eq!(
            detected(),
            std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
        );
        assert_eq!(fused(), FUSED || detected());
        force_plain(true);
        assert_eq!(fused(), FUSED);
        force_plain(false);
        assert_eq!(fused(), FUSED || detected());
    }

    #[test]
    fn fused_rounds_once() {
        // (1 + 2^-30)^2 = 1 + 2^-29 + 2^-60: the last term survives one rounding only.
        let tiny = 1.0 / (1u64 << 30) as f64;
        let x = 1.0 + tiny;
        let c = -(1.0 + 2.0 * tiny);
        assert_eq!(mul_add::<true>(x, x, c), tiny * tiny);
        assert_eq!(mul_add::<false>(x, x, c), 0.0);
    }
}
