//! Robots whose axes are driven by ferrocam servo axes: [`delta`], the three-arm parallel
//! robot of the ABB IRB 340 type.

pub mod delta;
