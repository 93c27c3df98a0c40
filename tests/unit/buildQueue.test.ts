// The build queue's frame order (buildQueue.ts): a build accumulates, extracts, and is
// finished a fixed number of frames after its extraction (its read-back collected), then
// its dependent work runs one unit per frame; buildNow and finishPending finish at once.
// The steps are a recorder of calls: the reference is the order the module documents.
import { describe, expect, it } from 'vitest';
import { BuildQueue, type BuildSteps, type PostBuildWork } from '../../web/src/capture/buildQueue';
import type { LayeredTarget } from '../../web/src/gpu/targets';

const MAP = { size: 32 } as LayeredTarget;

/**
 * A queue over `pending` probes, each build taking `imageFrames` frames of accumulation,
 * its read-back ready `readyAfter` frames after its extraction (or when `fence.passed`),
 * its IBL `postUnits` units.
 */
function recorder(pending: number[], imageFrames = 1, postUnits = 2, readyAfter = 2) {
  const fence = { passed: false, asked: [] as number[] };
  /** Begins answer 'wait' while this is true and the queue lets them wait (a radiometry solve on its way). */
  const solve = { onItsWay: false };
  const log: string[] = [];
  let frame = 0;
  let accumulated = 0;
  let building = -1;
  let post: { probe: number; left: number } | null = null;
  const steps: BuildSteps = {
    pendingBuilds: () => [...pending],
    begin: (p, mayWait) => {
      if (solve.onItsWay && mayWait) return log.push(`${frame} wait ${p}`), 'wait';
      log.push(`${frame} begin ${p}`);
      building = p;
      accumulated = 0;
      return true;
    },
    step: () => ++accumulated >= imageFrames,
    extract: () => void log.push(`${frame} extract ${building}`),
    extractionReady: (frames) => (fence.asked.push(frames), frames >= readyAfter || fence.passed),
    finish: () => {
      log.push(`${frame} finish ${building}`);
      pending.splice(pending.indexOf(building), 1);
      return { probe: building, radiance: MAP };
    },
    settle: () => {},
    completed: (p) => void log.push(`${frame} published ${p}`),
  };
  const work: PostBuildWork = {
    start: (p) => void (post = { probe: p, left: postUnits }),
    step: () => --post!.left === 0 && ((post = null), true),
    get inFlight() {
      return post?.probe ?? null;
    },
  };
  return { log, steps, work, fence, solve, tick: () => frame++ };
}

describe('BuildQueue', () => {
  it('finishes a build the set number of frames after its extraction, then runs its IBL, then the next build', () => {
    const r = recorder([4, 7]);
    const q = new BuildQueue(r.steps, r.work, 1);
    const finishedOn: number[] = [];
    for (let f = 0; f < 12; f++, r.tick()) if (q.advance()) finishedOn.push(f);
    expect(r.log).toEqual(['0 begin 4', '0 extract 4', '2 finish 4', '4 published 4', '5 begin 7', '5 extract 7', '7 finish 7', '9 published 7']);
    expect(finishedOn).toEqual([2, 7]);
  });

  it('holds the probe as in progress until it is finished', () => {
    const r = recorder([4]);
    const q = new BuildQueue(r.steps, r.work, 1);
    q.advance();
    expect(q.inProgress).toBe(4);
    q.advance();
    expect(q.inProgress).toBe(4);
    q.advance();
    expect(q.inProgress).toBeNull();
    expect(q.postInFlight).toBe(4);
  });

  it('asks each frame from the extraction on (0: its own frame) and finishes on the first ready one', () => {
    const r = recorder([4], 1, 2, 1000);
    const q = new BuildQueue(r.steps, r.work, 1);
    for (let f = 0; f < 5; f++, r.tick()) {
      if (f === 3) r.fence.passed = true;
      q.advance();
    }
    expect(r.fence.asked).toEqual([0, 1, 2, 3]);
    expect(r.log).toEqual(['0 begin 4', '0 extract 4', '3 finish 4']);
  });

  it('ready on its own frame, extracts and finishes on that frame (the first version)', () => {
    const r = recorder([4], 1, 2, 0);
    const q = new BuildQueue(r.steps, r.work, 1);
    expect(q.advance()).toBe(true);
    expect(r.log).toEqual(['0 begin 4', '0 extract 4', '0 finish 4']);
  });

  it('buildNow of the probe waiting for its read-back finishes that build, then builds it again from every image (as with its IBL in flight)', () => {
    const r = recorder([4]);
    const q = new BuildQueue(r.steps, r.work, 1);
    q.advance();
    q.buildNow(4);
    expect(r.log).toEqual(['0 begin 4', '0 extract 4', '0 finish 4', '0 published 4', '0 begin 4', '0 extract 4', '0 finish 4', '0 published 4']);
    expect(q.inProgress).toBeNull();
  });

  it('buildNow of another probe finishes the waiting build first', () => {
    const r = recorder([4]);
    const q = new BuildQueue(r.steps, r.work, 1);
    q.advance();
    q.buildNow(9);
    expect(r.log).toEqual(['0 begin 4', '0 extract 4', '0 finish 4', '0 published 4', '0 begin 9', '0 extract 9', '0 finish 9', '0 published 9']);
  });

  it('finishPending runs every build to its publication at once', () => {
    const r = recorder([4, 7], 3);
    const q = new BuildQueue(r.steps, r.work, 1);
    q.finishPending();
    expect(r.log).toEqual(['0 begin 4', '0 extract 4', '0 finish 4', '0 published 4', '0 begin 7', '0 extract 7', '0 finish 7', '0 published 7']);
  });

  it('finishInFlight finishes a build waiting for its read-back and its IBL, and starts no other', () => {
    const r = recorder([4, 7]);
    const q = new BuildQueue(r.steps, r.work, 1);
    q.advance();
    q.finishInFlight();
    expect(r.log).toEqual(['0 begin 4', '0 extract 4', '0 finish 4', '0 published 4']);
    expect(q.inProgress).toBeNull();
    expect(q.postInFlight).toBeNull();
  });

  it('a build that must wait (a solve on its way) is asked again each frame, and is not in progress meanwhile', () => {
    const r = recorder([4]);
    const q = new BuildQueue(r.steps, r.work, 1);
    r.solve.onItsWay = true;
    q.advance();
    expect(q.inProgress).toBeNull();
    r.tick();
    q.advance();
    r.solve.onItsWay = false;
    r.tick();
    q.advance();
    expect(r.log).toEqual(['0 wait 4', '1 wait 4', '2 begin 4', '2 extract 4']);
  });

  it('buildNow and finishPending never wait: they begin at once', () => {
    const r = recorder([4, 7]);
    const q = new BuildQueue(r.steps, r.work, 1);
    r.solve.onItsWay = true;
    q.buildNow(4);
    q.finishPending();
    expect(r.log).toEqual(['0 begin 4', '0 extract 4', '0 finish 4', '0 published 4', '0 begin 7', '0 extract 7', '0 finish 7', '0 published 7']);
  });

  it('reset drops an extracted build: it is begun again, not finished', () => {
    const r = recorder([4]);
    const q = new BuildQueue(r.steps, r.work, 1);
    q.advance();
    r.tick();
    q.reset();
    expect(q.inProgress).toBeNull();
    q.advance();
    expect(r.log).toEqual(['0 begin 4', '0 extract 4', '1 begin 4', '1 extract 4']);
  });
});
