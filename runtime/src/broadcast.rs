//! An `f64` beside lanes: the mixed operands of [`crate::lanes`], generic
//! over the lane type (so that a wider one, AVX-512's eight lanes, would
//! share them).
//!
//! Generated code writes `2.0 * x` or `mul_add(a, 0.5, c)` with `x`, `a`
//! or `c` on lanes: the `f64` stands for the same value in every lane. It
//! becomes lanes only beside lanes of the same path `F`, which vouch that
//! the path runs here ([`crate::fma::Path`]); so the conversion is out of
//! users' reach (sealed), and at least one operand is always lanes.

/// The operands of a lane type's `mul_add` ([`crate::lanes::mul_add`]):
/// each of lane type `V` or an `f64` (the same
/// in every lane), at least one of them `V`, whose path the result takes.
pub trait Operands<V>: sealed::Operands<V> {}

pub(crate) use sealed::Vector;

pub(crate) mod sealed {
    /// A lane type: `f64` lanes on one CPU path.
    pub trait Vector: Copy {
        /// `value` in every lane (`self` only vouches for the path).
        fn splat(self, value: f64) -> Self;
    }

    /// One operand: lanes as they are, an `f64` in every lane.
    pub trait Operand<V>: Copy {
        /// The value on lanes, `path` lanes that prove the path.
        fn on(self, path: V) -> V;
    }

    impl<V: Vector> Operand<V> for f64 {
        #[inline(always)]
        fn on(self, path: V) -> V {
            path.splat(self)
        }
    }

    impl<V: Vector> Operand<V> for V {
        #[inline(always)]
        fn on(self, _: V) -> V {
            self
        }
    }

    /// Three operands, one of them lanes.
    pub trait Operands<V>: Copy {
        /// The three on lanes.
        fn on_lanes(self) -> [V; 3];
    }
}

/// The [`Operands`] impls of a triple whose lanes operand is `$lanes`.
macro_rules! operands {
    ($(($x:ident, $y:ident, $c:ident) => $lanes:tt;)*) => {$(
        impl<V: Vector> Operands<V> for ($x, $y, $c) {}

        impl<V: Vector> sealed::Operands<V> for ($x, $y, $c) {
            #[inline(always)]
            fn on_lanes(self) -> [V; 3] {
                use sealed::Operand as _;
                let path = self.$lanes;
                [self.0.on(path), self.1.on(path), self.2.on(path)]
            }
        }
    )*};
}

operands! {
    (V, V, V) => 0;
    (V, V, f64) => 0;
    (V, f64, V) => 0;
    (V, f64, f64) => 0;
    (f64, V, V) => 1;
    (f64, V, f64) => 1;
    (f64, f64, V) => 2;
}

/// The three of a `mul_add` on lanes.
#[inline(always)]
pub(crate) fn on_lanes<V, X, Y, C>(x: X, y: Y, c: C) -> [V; 3]
where
    (X, Y, C): Operands<V>,
{
    sealed::Operands::on_lanes((x, y, c))
}

/// `V op f64` and `f64 op V` for `+ - * /`, through `V op V` with the
/// `f64` in every lane. `$lanes` is a lane type generic over `const F: bool`.
macro_rules! f64_operators {
    ($lanes:ident) => {
        $crate::broadcast::f64_operators!($lanes: Add add, Sub sub, Mul mul, Div div);
    };
    ($lanes:ident: $($trait:ident $method:ident),*) => {$(
        impl<const F: bool> core::ops::$trait<f64> for $lanes<F> {
            type Output = Self;

            #[inline(always)]
            fn $method(self, other: f64) -> Self {
                use $crate::broadcast::Vector as _;
                core::ops::$trait::$method(self, self.splat(other))
            }
        }

        impl<const F: bool> core::ops::$trait<$lanes<F>> for f64 {
            type Output = $lanes<F>;

            #[inline(always)]
            fn $method(self, other: $lanes<F>) -> $lanes<F> {
                use $crate::broadcast::Vector as _;
                core::ops::$trait::$method(other.splat(self), other)
            }
        }
    )*};
}

pub(crate) use f64_operators;
