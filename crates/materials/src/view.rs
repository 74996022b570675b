//! How a material is looked at: the flat texture or a lit sphere, pan and zoom, the light.
//!
//! Every material is shaded on a [`Texel`]: a texture coordinate `uv`, the time, and the
//! surface frame there. The view makes texels from screen positions `p` (x to the right, y
//! up, the image's height spanning -1 to 1): flat, `uv = p * zoom + center` on a plane facing
//! the viewer; on the sphere, the visible hemisphere of a unit sphere, mapped to the disc
//! `|q| <= 1` by the stereographic projection `q = (x, y) / (1 + z)`, which keeps angles, so
//! cells stay round. A material returns a [`Surface`] (albedo, the gradient of its height,
//! gloss), and [`View::light`] turns that into a colour: the bumped normal is
//! `normalize(N - dh/du T_u - dh/dv T_v)` (heights in texture units, so the relief does not
//! change with zoom), lit by one distant light (Lambert plus Blinn-Phong), in linear RGB.

use worley_shade::{Real, Vec2, Vec3};

use crate::params::Params;

/// The view's parameters, as declared by [`View::declare`].
#[derive(Clone, Copy, Debug)]
pub struct View<R: Real> {
    sphere: R::M,
    center: Vec2<R>,
    zoom: R,
    light: Vec3<R>,
    ambient: R,
    time: R,
}

/// Where a material is shaded: the texture coordinate, the time, the surface frame.
#[derive(Clone, Copy, Debug)]
pub struct Texel<R: Real> {
    /// The texture coordinate.
    pub uv: Vec2<R>,
    /// Time, in loops of the animation (moving feature points return after one).
    pub time: R,
    normal: Vec3<R>,
    tangent_u: Vec3<R>,
    tangent_v: Vec3<R>,
    inside: R::M,
}

/// What a material says about one texel.
#[derive(Clone, Copy, Debug)]
pub struct Surface<R: Real> {
    /// Linear RGB reflectance (or, for an unlit material, the colour shown flat).
    pub albedo: Vec3<R>,
    /// Gradient of the height with respect to `uv` (zero for a smooth surface).
    pub slope: Vec2<R>,
    /// Strength of the specular highlight, 0 for matte.
    pub gloss: R,
    /// Highlight exponent (higher is tighter).
    pub shininess: R,
    /// Raw values the material is made of (basis functions and such), named by
    /// [`Shader::CHANNELS`](crate::Shader::CHANNELS); only the first few are used.
    pub channels: [R; 4],
}

impl<R: Real> Surface<R> {
    /// A matte, smooth surface of colour `albedo`.
    #[inline(always)]
    #[must_use]
    pub fn matte(albedo: Vec3<R>, channels: [R; 4]) -> Self {
        Surface {
            albedo,
            slope: Vec2::splat(R::zero()),
            gloss: R::zero(),
            shininess: R::splat(16.0),
            channels,
        }
    }
}

#[inline(always)]
fn vec3<R: Real>(x: R, y: R, z: R) -> Vec3<R> {
    worley_shade::Tuple([x, y, z])
}

impl<R: Real> View<R> {
    /// Declares the view's parameters (shared by every material) and reads them.
    #[inline(always)]
    pub fn declare(p: &mut impl Params<R>) -> Self {
        let sphere = p.toggle("sphere", false, "Show the material on a lit sphere instead of flat.");
        let cx = p.float("center_x", 0.0, -1000.0..=1000.0, "Texture coordinate at the centre (x).");
        let cy = p.float("center_y", 0.0, -1000.0..=1000.0, "Texture coordinate at the centre (y).");
        let zoom = p.float("zoom", 1.0, 0.05..=20.0, "Texture units from the centre to the top edge.");
        let az = p.float("light_azimuth", 135.0, 0.0..=360.0, "Direction the light comes from, in degrees.");
        let el = p.float(
            "light_elevation",
            50.0,
            5.0..=90.0,
            "Height of the light above the surface, in degrees.",
        );
        let ambient = p.float("ambient", 0.25, 0.0..=1.0, "Light that reaches every point.");
        let time = p.float("time", 0.0, 0.0..=1.0e6, "Time, in loops of the animation.");
        let (az, el) = (az * (std::f32::consts::PI / 180.0), el * (std::f32::consts::PI / 180.0));
        let light = vec3(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        View { sphere, center: worley_shade::Tuple([cx, cy]), zoom, light, ambient, time }
    }

    /// Declares the view's parameters and returns it with the texel seen at screen position
    /// `pos`: the start of every pixel.
    #[inline(always)]
    pub fn at(p: &mut impl Params<R>, pos: Vec2<R>) -> (Self, Texel<R>) {
        let view = View::declare(p);
        let t = view.texel(pos);
        (view, t)
    }

    /// The texel seen at screen position `p`.
    #[inline(always)]
    #[must_use]
    pub fn texel(&self, p: Vec2<R>) -> Texel<R> {
        let (x, y) = (p.0[0], p.0[1]);
        let r2 = x * x + y * y;
        let z = (R::one() - r2).max(R::zero()).sqrt();
        let zp = R::one() + z;
        let (qx, qy) = (x / zp, y / zp);
        let s = R::one() + qx * qx + qy * qy;
        let is = s.recip();
        let sphere = self.sphere;
        let (u, v) = (R::select(sphere, qx, x), R::select(sphere, qy, y));
        let one = R::one();
        let zero = R::zero();
        let tu = vec3(
            R::select(sphere, (s - qx * qx * 2.0) * is, one),
            R::select(sphere, -(qx * qy * 2.0) * is, zero),
            R::select(sphere, -(qx * 2.0) * is, zero),
        );
        let tv = vec3(
            R::select(sphere, -(qx * qy * 2.0) * is, zero),
            R::select(sphere, (s - qy * qy * 2.0) * is, one),
            R::select(sphere, -(qy * 2.0) * is, zero),
        );
        let normal = vec3(R::select(sphere, x, zero), R::select(sphere, y, zero), R::select(sphere, z, one));
        Texel {
            uv: worley_shade::Tuple([u * self.zoom + self.center.0[0], v * self.zoom + self.center.0[1]]),
            time: self.time,
            normal,
            tangent_u: tu,
            tangent_v: tv,
            inside: r2.lt(one) | !sphere,
        }
    }

    /// The colour of `s` at `t`: lit on the sphere, and flat either lit (`lit`, for bump-mapped
    /// materials) or as the albedo itself. Outside the sphere, black.
    #[inline(always)]
    #[must_use]
    pub fn light(&self, t: &Texel<R>, s: &Surface<R>, lit: bool) -> Vec3<R> {
        let n = (t.normal - t.tangent_u * s.slope.0[0] - t.tangent_v * s.slope.0[1]).normalize();
        let h = (self.light + vec3(R::zero(), R::zero(), R::one())).normalize();
        let diffuse = n.dot(self.light).max(R::zero());
        let facing = n.dot(self.light).gt(R::zero());
        let spec = R::select(facing, n.dot(h).max(R::splat(1e-6)).pow(s.shininess) * s.gloss, R::zero());
        let shade = self.ambient + (R::one() - self.ambient) * diffuse;
        let lit_color = s.albedo * shade + Vec3::splat(spec);
        let flat = if lit { lit_color } else { s.albedo };
        let background = Vec3::splat(R::zero());
        let shown = Vec3::select_all(self.sphere, lit_color, flat);
        Vec3::select_all(t.inside, shown, background)
    }
}

/// The sample grid of a `width` x `height` view: pixel centres, square pixels, y up, the
/// image's height spanning -1 to 1 (what `p` means to [`View::texel`]).
#[must_use]
pub fn view_grid(width: u32, height: u32) -> worley_shade::Grid {
    let px = 2.0 / height as f32;
    worley_shade::Grid {
        size: [width, height, 1],
        origin: [(px - width as f32 * px) * 0.5, 1.0 - px * 0.5, 0.0, 0.0],
        step: [[px, 0.0, 0.0, 0.0], [0.0, -px, 0.0, 0.0], [0.0; 4]],
    }
}
