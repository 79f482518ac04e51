/* `render trace SCENE --ray OX,OY,OZ,DX,DY,DZ [--lambda NM] [--branch r|t,...] [--max-vertices N]
 * [--json]` (docs/trace.md, docs/cli.md): one ray followed through the scene's specular
 * interfaces with the renderer's physics (host/render/trace_stage.h), its vertices and the
 * cumulative polarization ray-tracing matrix printed as text or JSON. */
#ifndef GJ_CLI_TRACE_H
#define GJ_CLI_TRACE_H

/* argv[0] is "trace". Returns an exit code (core/exit_codes.h). */
int gj_cli_trace(int argc, char **argv);

#endif
