//! `ferrocam demo`: the main job on the built-in reference mechanism.

use ferrocam::load::Load;

/// `ferrocam demo` takes no arguments.
#[derive(clap::Args)]
pub struct Args {}

/// Prints the reference mechanism's inertia along the stroke.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    let load = ferrocam::reference::load();
    println!("theta_deg  J_l [kg·m²]");
    for i in 0..=10 {
        let theta = load.stroke() * f64::from(i) / 10.0;
        println!("{:9.2}  {:.6}", theta.to_degrees(), load.inertia(theta).0);
    }
    Ok(())
}
