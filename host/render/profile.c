/* Kernel profile (see profile.h). */
#include "render/profile.h"

#include "core/atomic_file.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GJ_NV_CC_MAJOR 0x4000
#define GJ_NV_CC_MINOR 0x4001
#define GJ_NV_REGS_PER_BLOCK 0x4002
#define GJ_NV_WARP_SIZE 0x4003

int gj_profile_nv_registers(const char *log, const char *kernel)
{
    if (!log || !kernel) return -1;
    char key[160];
    snprintf(key, sizeof(key), "entry function '%s'", kernel);
    const char *p = strstr(log, key);
    if (!p) return -1;
    const char *u = strstr(p, "Used ");
    const char *next = strstr(p + strlen(key), "entry function '");
    if (!u || (next && u > next)) return -1;
    return atoi(u + 5);
}

/* Theoretical occupancy of an NVIDIA SM (CUDA occupancy rules: registers are
 * allocated per warp in units of 256, warps per SM and blocks per SM limited by
 * the compute capability). */
static double nv_occupancy(const gj_cl *cl, int regs, size_t local_size)
{
    if (regs <= 0 || !strstr(cl->extensions, "cl_nv_device_attribute_query")) return -1.0;
    cl_uint major = 0, minor = 0, regs_sm = 65536, warp = 32;
    clGetDeviceInfo(cl->device, GJ_NV_CC_MAJOR, sizeof(major), &major, NULL);
    clGetDeviceInfo(cl->device, GJ_NV_CC_MINOR, sizeof(minor), &minor, NULL);
    clGetDeviceInfo(cl->device, GJ_NV_REGS_PER_BLOCK, sizeof(regs_sm), &regs_sm, NULL);
    clGetDeviceInfo(cl->device, GJ_NV_WARP_SIZE, sizeof(warp), &warp, NULL);
    int cc = (int)(major * 10 + minor);
    int max_warps = cc >= 90 ? 64 : cc == 89 ? 48 : cc == 86 || cc == 87 ? 48 : cc >= 80 ? 64 : cc >= 75 ? 32 : 64;
    int max_blocks = cc >= 90 ? 32 : cc == 89 ? 24 : cc >= 86 ? 16 : cc >= 80 ? 32 : 16;
    if (local_size == 0) local_size = 64;
    int wpb = (int)((local_size + warp - 1) / warp);
    int regs_warp = ((regs * (int)warp + 255) / 256) * 256;
    int warps_regs = (int)(regs_sm / (cl_uint)regs_warp);
    int blocks = warps_regs / wpb;
    if (blocks > max_blocks) blocks = max_blocks;
    if (blocks * wpb > max_warps) blocks = max_warps / wpb;
    return (double)(blocks * wpb) / max_warps;
}

int gj_profile_add_kernel(gj_profile *p, const gj_cl *cl, cl_kernel k, const char *name, const char *build_log)
{
    if (p->num_kernels >= GJ_PROFILE_MAX_KERNELS) return GJ_PROFILE_MAX_KERNELS - 1;
    int idx = p->num_kernels++;
    gj_kernel_profile *kp = &p->k[idx];
    memset(kp, 0, sizeof(*kp));
    snprintf(kp->name, sizeof(kp->name), "%s", name);
    snprintf(p->device, sizeof(p->device), "%s", cl->device_name);
    clGetKernelWorkGroupInfo(k, cl->device, CL_KERNEL_WORK_GROUP_SIZE, sizeof(size_t), &kp->work_group_size, NULL);
    clGetKernelWorkGroupInfo(k, cl->device, CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE, sizeof(size_t),
                             &kp->preferred_multiple, NULL);
    cl_ulong pm = 0, lm = 0;
    clGetKernelWorkGroupInfo(k, cl->device, CL_KERNEL_PRIVATE_MEM_SIZE, sizeof(pm), &pm, NULL);
    clGetKernelWorkGroupInfo(k, cl->device, CL_KERNEL_LOCAL_MEM_SIZE, sizeof(lm), &lm, NULL);
    kp->private_mem = pm;
    kp->local_mem = lm;
    kp->registers = gj_profile_nv_registers(build_log, name);
    if (kp->registers > 0) snprintf(p->register_source, sizeof(p->register_source), "-cl-nv-verbose build log");
    kp->occupancy = -1.0;
    return idx;
}

void gj_profile_launch(gj_profile *p, int idx, size_t global, size_t local, cl_event ev)
{
    gj_kernel_profile *kp = &p->k[idx];
    kp->launches++;
    kp->global_size = global;
    kp->local_size = local;
    if (ev) kp->total_ms += gj_cl_event_ms(ev);
}

void gj_profile_live(gj_profile *p, int iter, double fraction)
{
    if (iter >= GJ_PROFILE_MAX_ITERS) iter = GJ_PROFILE_MAX_ITERS - 1;
    if (iter + 1 > p->num_iters) p->num_iters = iter + 1;
    p->live_sum[iter] += fraction;
    p->live_count[iter]++;
}

static double kernel_total_ms(const gj_profile *p)
{
    double t = 0.0;
    for (int i = 0; i < p->num_kernels; i++) t += p->k[i].total_ms;
    return t;
}

void gj_profile_print(const gj_profile *p, FILE *out)
{
    double tot = kernel_total_ms(p);
    fprintf(out, "profile (%s, %llu path slots, %.3f s of passes, %.3f s in kernels)\n", p->device,
            (unsigned long long)p->slots, p->frame_seconds, tot / 1000.0);
    fprintf(out, "  %-18s %8s %11s %10s %6s %9s %6s %6s %6s %8s %6s %5s %5s\n", "kernel", "launches", "total ms",
            "mean ms", "share", "global", "local", "wgmax", "pref", "private", "local", "regs", "occ");
    for (int i = 0; i < p->num_kernels; i++) {
        const gj_kernel_profile *k = &p->k[i];
        if (!k->launches) continue;   /* the five stages under the fused kernel, or it under them */
        char regs[16] = "n/a", occ[16] = "n/a";
        if (k->registers > 0) snprintf(regs, sizeof(regs), "%d", k->registers);
        if (k->occupancy >= 0.0) snprintf(occ, sizeof(occ), "%.0f%%", 100.0 * k->occupancy);
        fprintf(out, "  %-18s %8llu %11.2f %10.4f %5.1f%% %9zu %6zu %6zu %6zu %8llu %6llu %5s %5s\n", k->name,
                (unsigned long long)k->launches, k->total_ms, k->launches ? k->total_ms / k->launches : 0.0,
                tot > 0 ? 100.0 * k->total_ms / tot : 0.0, k->global_size, k->local_size, k->work_group_size,
                k->preferred_multiple, (unsigned long long)k->private_mem, (unsigned long long)k->local_mem, regs, occ);
    }
    double s = p->frame_seconds > 0 ? p->frame_seconds : 1e-9;
    fprintf(out, "  rays: camera %.3f M (%.2f M/s), extension %.3f M (%.2f M/s), shadow %.3f M (%.2f M/s)\n",
            p->camera_rays / 1e6, p->camera_rays / 1e6 / s, p->extension_rays / 1e6, p->extension_rays / 1e6 / s,
            p->shadow_rays / 1e6, p->shadow_rays / 1e6 / s);
    if (!p->num_iters) return;   /* the fused kernel: no wavefront iterations */
    fprintf(out, "  live path slots per wavefront iteration:");
    for (int i = 0; i < p->num_iters; i++)
        fprintf(out, " %d:%.2f", i, p->live_count[i] ? p->live_sum[i] / p->live_count[i] : 0.0);
    fprintf(out, "\n");
}

int gj_profile_write_json(const gj_profile *p, const char *path, char *err, size_t errlen)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "device", p->device);
    cJSON_AddNumberToObject(root, "path_slots", (double)p->slots);
    cJSON_AddNumberToObject(root, "frame_seconds", p->frame_seconds);
    double tot = kernel_total_ms(p);
    cJSON *ks = cJSON_AddArrayToObject(root, "kernels");
    for (int i = 0; i < p->num_kernels; i++) {
        const gj_kernel_profile *k = &p->k[i];
        if (!k->launches) continue;
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", k->name);
        cJSON_AddNumberToObject(o, "launches", (double)k->launches);
        cJSON_AddNumberToObject(o, "total_ms", k->total_ms);
        cJSON_AddNumberToObject(o, "mean_ms", k->launches ? k->total_ms / k->launches : 0.0);
        cJSON_AddNumberToObject(o, "share", tot > 0 ? k->total_ms / tot : 0.0);
        cJSON_AddNumberToObject(o, "global_work_size", (double)k->global_size);
        cJSON_AddNumberToObject(o, "local_work_size", (double)k->local_size);
        cJSON_AddNumberToObject(o, "kernel_work_group_size", (double)k->work_group_size);
        cJSON_AddNumberToObject(o, "preferred_work_group_size_multiple", (double)k->preferred_multiple);
        cJSON_AddNumberToObject(o, "private_mem_bytes", (double)k->private_mem);
        cJSON_AddNumberToObject(o, "local_mem_bytes", (double)k->local_mem);
        if (k->registers > 0) cJSON_AddNumberToObject(o, "registers", k->registers);
        else cJSON_AddNullToObject(o, "registers");
        if (k->occupancy >= 0) cJSON_AddNumberToObject(o, "theoretical_occupancy", k->occupancy);
        else cJSON_AddNullToObject(o, "theoretical_occupancy");
        cJSON_AddItemToArray(ks, o);
    }
    cJSON *live = cJSON_AddArrayToObject(root, "live_fraction_per_iteration");
    for (int i = 0; i < p->num_iters; i++)
        cJSON_AddItemToArray(live, cJSON_CreateNumber(p->live_count[i] ? p->live_sum[i] / p->live_count[i] : 0.0));
    cJSON *rays = cJSON_AddObjectToObject(root, "rays");
    double s = p->frame_seconds > 0 ? p->frame_seconds : 1e-9;
    cJSON_AddNumberToObject(rays, "camera", (double)p->camera_rays);
    cJSON_AddNumberToObject(rays, "extension", (double)p->extension_rays);
    cJSON_AddNumberToObject(rays, "shadow", (double)p->shadow_rays);
    cJSON_AddNumberToObject(rays, "camera_per_s", p->camera_rays / s);
    cJSON_AddNumberToObject(rays, "extension_per_s", p->extension_rays / s);
    cJSON_AddNumberToObject(rays, "shadow_per_s", p->shadow_rays / s);
    char *txt = cJSON_Print(root);
    cJSON_Delete(root);
    size_t n = txt ? strlen(txt) : 0;
    char *line = txt ? realloc(txt, n + 1) : NULL;
    if (!line) {
        free(txt);
        snprintf(err, errlen, "%s: out of memory for the profile JSON", path);
        return 5;
    }
    line[n] = '\n'; /* the JSON and a newline, no terminator written */
    int rc = gj_atomic_write_bytes(path, line, n + 1, err, errlen) ? 5 : 0;
    free(line);
    return rc;
}

double gj_profile_nv_occupancy(const gj_cl *cl, int regs, size_t local_size)
{
    return nv_occupancy(cl, regs, local_size);
}
