// The page's side of the spread worker (spread-worker.js): one job at a time, progress as it
// comes, and cancel by terminating the worker (a fresh one starts with the next job), so a
// job never has to poll for a stop and the page's thread never runs the sampling.

/** Jobs for the worker: `run(job, onProgress)` resolves to its result message. */
export function createSpreadJobs() {
  let worker = null;
  let next = 0;
  let current = null; // {id, resolve, reject, onProgress}

  function start() {
    worker = new Worker(new URL('./spread-worker.js', import.meta.url), { type: 'module' });
    worker.onmessage = (e) => {
      const m = e.data;
      if (!current || m.id !== current.id) return;
      if (m.type === 'progress') {
        current.onProgress?.(m.done, m.of);
        return;
      }
      const job = current;
      current = null;
      if (m.type === 'error') job.reject(new Error(m.message));
      else job.resolve(m);
    };
    worker.onerror = (e) => {
      e.preventDefault();
      const job = current;
      current = null;
      worker?.terminate();
      worker = null;
      job?.reject(new Error(e.message || 'the sampling worker failed'));
    };
  }

  /** Run `job` ({type, ...}); a job under way is cancelled first. */
  function run(job, onProgress) {
    cancel();
    if (!worker) start();
    const id = ++next;
    return new Promise((resolve, reject) => {
      current = { id, resolve, reject, onProgress };
      const transfer = job.theta ? [job.theta.buffer] : [];
      worker.postMessage({ ...job, id }, transfer);
    });
  }

  /** Stop the job under way (its promise rejects with `cancelled: true`); false if none. */
  function cancel() {
    if (!current) return false;
    const job = current;
    current = null;
    worker?.terminate();
    worker = null;
    const err = new Error('cancelled');
    err.cancelled = true;
    job.reject(err);
    return true;
  }

  return {
    run,
    cancel,
    get busy() {
      return current !== null;
    },
    destroy() {
      cancel();
      worker?.terminate();
      worker = null;
    },
  };
}
