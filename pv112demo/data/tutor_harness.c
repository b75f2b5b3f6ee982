/* Frame-time harness around an unmodified Nate Robins tutor (built outside the project).
 * The perf team's harness (/work/shared/perf/harness.c), used by `python -m pv112demo.bench
 * --tutors DIR` (pv112demo/bench_real.py), which compiles it beside the tutors' sources in a
 * temporary folder: the tutors' code is included at build time and never kept in the project.
 * Build: gcc -O2 -DTUTOR='"lightmaterial.c"' -o lm_bench harness.c glm.c -lglut -lGLU -lGL -lm
 * The tutor's main() becomes tutor_main(); its final glutMainLoop() call becomes
 * bench_mainloop(), which reshapes the top window to BENCH_W x BENCH_H (so main_reshape lays
 * the sub-windows out as the tutor does), installs an idle callback that calls the tutor's
 * own redisplay_all() (what every drag does: command, world and screen sub-windows redrawn and
 * swapped), and then enters the real glutMainLoop().  One main-loop iteration = one frame.
 * BENCH_FIRST=1: print "FIRST wall=<CLOCK_REALTIME s> cpu=<process CPU s>" once the first frame
 * at the full size has been drawn and swapped, and exit (the start-up measurement).
 */
#include <GL/glut.h>
#include <time.h>
#include <sys/resource.h>
#include <unistd.h>
#define main tutor_main
#define glutMainLoop bench_mainloop
#define glutDisplayFunc bench_displayfunc
void bench_mainloop(void);
void bench_displayfunc(void (*f)(void));
#include TUTOR
#undef main
#undef glutMainLoop
#undef glutDisplayFunc

static int b_warm = 60, b_frames = 300, b_count = 0, b_w = 1280, b_h = 720, b_started = 0;
static double b_t0, b_cpu0, b_x0;
static int b_first = 0;

/* This process's CPU time (all threads: llvmpipe's rasterizer threads too), seconds. */
static double cpu_s(void)
{
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec
         + ru.ru_stime.tv_usec * 1e-6;
}

/* The X server's CPU time (utime + stime of XVFB_PID from /proc), seconds; 0 if unknown. */
static double xvfb_s(void)
{
  const char *pid = getenv("XVFB_PID");
  char path[64], buf[1024], *p;
  unsigned long ut = 0, st = 0;
  FILE *f;
  int i;
  if (!pid || !*pid) return 0;
  snprintf(path, sizeof path, "/proc/%s/stat", pid);
  if (!(f = fopen(path, "r"))) return 0;
  if (!fgets(buf, sizeof buf, f)) { fclose(f); return 0; }
  fclose(f);
  p = strrchr(buf, ')');
  for (i = 0; p && i < 12; i++) p = strchr(p + 1, ' ');  /* to field 14 (utime) */
  if (p) sscanf(p + 1, "%lu %lu", &ut, &st);
  return (ut + st) / (double)sysconf(_SC_CLK_TCK);
}
static const char *b_shot = NULL, *b_name = TUTOR;

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* Each window's display callback, timed (it ends in glutSwapBuffers, which waits for
 * llvmpipe to finish and copies the back buffer to the X window). */
static void (*b_disp[16])(void);
static double b_disp_t[16];
static int b_measuring = 0;
static void b_wrap(void)
{
  int w = glutGetWindow();
  double t = now_s();
  b_disp[w]();
  if (b_measuring) b_disp_t[w] += now_s() - t;
}
void bench_displayfunc(void (*f)(void))
{
  b_disp[glutGetWindow()] = f;
  glutDisplayFunc(b_wrap);
}

static void bench_idle(void)
{
  if (!b_started) {            /* wait until the reshape to b_w x b_h has arrived */
    glutSetWindow(window);
    if (glutGet(GLUT_WINDOW_WIDTH) != b_w || glutGet(GLUT_WINDOW_HEIGHT) != b_h) {
      redisplay_all();
      return;
    }
    b_started = 1;
  }
  b_count++;
  if (b_first && b_count == 2) {  /* idle #1 posted the redisplays; they have run: frame one */
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    printf("FIRST wall=%.6f cpu=%.6f\n", ts.tv_sec + ts.tv_nsec * 1e-9, cpu_s());
    fflush(stdout);
    exit(0);
  }
  if (b_count == b_warm) {
    b_t0 = now_s();
    b_cpu0 = cpu_s();
    b_x0 = xvfb_s();
    b_measuring = 1;
  } else if (b_count == b_warm + b_frames) {
    double ms = (now_s() - b_t0) * 1000.0 / b_frames;
    double cpu_ms = (cpu_s() - b_cpu0) * 1000.0 / b_frames;
    double x_ms = (xvfb_s() - b_x0) * 1000.0 / b_frames;
    int sw, sh, cw, ch;
    glutSetWindow(screen);
    sw = glutGet(GLUT_WINDOW_WIDTH); sh = glutGet(GLUT_WINDOW_HEIGHT);
    glutSetWindow(command);
    cw = glutGet(GLUT_WINDOW_WIDTH); ch = glutGet(GLUT_WINDOW_HEIGHT);
    printf("RESULT tutor=%s ms_per_frame=%.3f fps=%.1f frames=%d warm=%d window=%dx%d "
           "view=%dx%d command=%dx%d renderer=\"%s\" obj_triangles=%d cpu_ms=%.2f xvfb_cpu_ms=%.2f\n",
           b_name, ms, 1000.0 / ms, b_frames, b_warm, b_w, b_h, sw, sh, cw, ch,
           (const char*)glGetString(GL_RENDERER), pmodel ? (int)pmodel->numtriangles : 0, cpu_ms, x_ms);
    printf("SPLIT tutor=%s world_ms=%.3f screen_ms=%.3f command_ms=%.3f top_ms=%.3f\n", b_name,
           b_disp_t[world] * 1000 / b_frames, b_disp_t[screen] * 1000 / b_frames,
           b_disp_t[command] * 1000 / b_frames, b_disp_t[window] * 1000 / b_frames);
    fflush(stdout);
    b_measuring = 0;
    if (b_shot) {
      char cmd[512];
      glutSetWindow(window);   /* the top window's labels too, then everything once more */
      glutPostRedisplay();
      glutMainLoopEvent();
      redisplay_all();
      glutMainLoopEvent();
      glFinish();
      snprintf(cmd, sizeof cmd, "import -window root '%s'", b_shot);
      if (system(cmd) != 0) fprintf(stderr, "harness: import failed\n");
    }
    exit(0);
  }
#ifdef SPIN
  spin_x = (b_count % 7) - 3;  /* lightmaterial: a screen-view drag changes the spin */
  spin_y = (b_count % 5) - 2;
#endif
  redisplay_all();
}

void bench_mainloop(void)
{
  const char *e;
  if ((e = getenv("BENCH_WARM"))) b_warm = atoi(e);
  if ((e = getenv("BENCH_FRAMES"))) b_frames = atoi(e);
  if ((e = getenv("BENCH_W"))) b_w = atoi(e);
  if ((e = getenv("BENCH_H"))) b_h = atoi(e);
  b_shot = getenv("BENCH_SHOT");
  b_first = getenv("BENCH_FIRST") != NULL;
  glutSetWindow(window);
  glutPositionWindow(0, 0);
  glutReshapeWindow(b_w, b_h);
  glutIdleFunc(bench_idle);
  glutMainLoop();
}

int main(int argc, char **argv)
{
  return tutor_main(argc, argv);
}
