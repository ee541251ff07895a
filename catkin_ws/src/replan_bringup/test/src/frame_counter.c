/* Counts the frames an OpenGL program (rviz) shows: preloaded (LD_PRELOAD), it wraps glXSwapBuffers and appends
 * the CLOCK_MONOTONIC time of every swap (s) as one line to the file $REPLAN_FRAME_LOG. The rviz screenshot test
 * reads the frame rate from it; rviz's own fps label is a widget in the status bar, not readable from outside. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef void (*SwapBuffers)(void* display, unsigned long drawable);

void glXSwapBuffers(void* display, unsigned long drawable) {
  static SwapBuffers real = NULL;
  static FILE* log = NULL;
  static int opened = 0;
  if (real == NULL) real = (SwapBuffers)dlsym(RTLD_NEXT, "glXSwapBuffers");
  if (real != NULL) real(display, drawable);
  if (!opened) {
    const char* path = getenv("REPLAN_FRAME_LOG");
    log = path != NULL ? fopen(path, "a") : NULL;
    opened = 1;
  }
  if (log == NULL) return;
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  fprintf(log, "%.6f\n", now.tv_sec + 1e-9 * now.tv_nsec);
  fflush(log);
}
