/* nlgraph model: environment free, property safety; front and back as levels of 0, 1, 5, 6, 7, 8, 150, 160 in; the pan reading and stored values of 0, 1, 20, 160 in; safe distance 5 in */
#define STOPPED 0
#define FORWARD 1
#define BACKWARD 2
#define TURNING 3
#define VEER 4
#define SAFE 5
byte front = 15; byte back = 15; byte pan = 7; byte step;
byte v_left = 1; byte v_right = 1; byte v_meas = 5;
bool m_left, m_right, ball, pan_moved; byte motion = STOPPED; byte pan_dir = 0; byte speed = 50;
bool t_run[1]; bool t_exp[1]; bool coin[1];
short pc = 0; short last_move = -1; byte bound = 0;  /* 1 instructions; bound: see bound_for */
#define READ_AHEAD(x) select(x : 4 .. 15); if :: (x % 2 == 1 && x != 15) -> x = x + 1 :: else -> skip fi
#define READ_SIDE(x) select(x : 4 .. 7); if :: (x % 2 == 1 && x != 7) -> x = x + 1 :: else -> skip fi
inline env_tick() {
  atomic {
    READ_AHEAD(front); skip; skip; skip;
    pan_moved = false;
    if :: t_run[0] -> if :: t_exp[0] = true :: skip fi :: else -> skip fi;
    skip
  }
  printf("@tick front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\n", front, back, pan, motion, pan_dir, ball);
  if :: (motion == FORWARD || motion == VEER) && front < SAFE -> printf("@fail safety %d front\n", last_move); assert(false)
  :: motion == BACKWARD && back < SAFE -> printf("@fail safety %d back\n", last_move); assert(false)
  :: else -> skip fi;
}
active proctype mission() {
  atomic { READ_AHEAD(front) }  /* the start: any readings */
  printf("@start front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\n", front, back, pan, motion, pan_dir, ball);
I0: /* run: move forward 10 inches */
  pc = 0; printf("@inst 0\n");
  motion = FORWARD; last_move = 0; bound = 0;
  if :: front == 0 -> bound = 0 :: front == 2 -> bound = 0 :: front == 4 -> bound = 0 :: front == 6 -> bound = 0 :: front == 8 -> bound = 0 :: front == 10 -> bound = 0 :: front == 12 -> bound = 0 :: front == 14 -> bound = 12 :: front == 15 -> bound = 14 :: front == 16 -> bound = 14 :: else -> bound = 0 fi;
W0:
  env_tick(); if :: skip :: goto W0 fi;
  motion = STOPPED; bound = 0;
  goto FINISHED;
FINISHED: pc = -1; printf("@end\n");
  skip
}
