// Control of the GLX shim (glx_shim.c): active only while the OSMesa backend renders.
#pragma once

extern "C" {
void rl_glx_shim_set_active(int active);
int rl_glx_shim_is_active(void);
}
