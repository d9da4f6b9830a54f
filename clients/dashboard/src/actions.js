// Cancel / re-run / delete buttons as the caller's role and the job's state allow:
// viewer none; submitter cancel (own jobs) and re-run; admin all. Cancel while queued or running,
// re-run and delete once finished.
import {api} from './api.js';
import {h} from './dom.js';
import {showError} from './errors.js';
import {isFinal} from './format.js';
import {caller} from './session.js';

const kDeleteConfirm_ms = 4000;  // a delete cannot be undone: the second click must follow soon

export function allowedActions(job) {
  const {name, role} = caller();
  const final = isFinal(job.state);
  const own = !job.owner || job.owner === name;
  const submitter = role === 'submitter' || role === 'admin';
  return {
    cancel: !final && (role === 'admin' || (role === 'submitter' && own)),
    rerun: final && submitter,
    delete: final && role === 'admin',
  };
}

// onDone(kind, response) after a successful action: 'cancel' (response.job), 'rerun' (the new
// job in response.job), 'delete'.
export function actionButtons(job, {onDone, compact = false} = {}) {
  const allowed = allowedActions(job);
  const buttons = [];
  const run = async (button, kind, call) => {
    button.disabled = true;
    try {
      const response = await call();
      onDone?.(kind, response);
    } catch (e) {
      showError(e, `${kind} ${job.job_id}`);
    } finally {
      button.disabled = false;
    }
  };
  if (allowed.cancel) {
    const b = h('button', {type: 'button', class: 'btn btn-warn', testid: 'cancel-button', title: 'Stop this job'}, 'Cancel');
    b.addEventListener('click', () => run(b, 'cancel', () => api.cancelJob(job.job_id)));
    buttons.push(b);
  }
  if (allowed.rerun) {
    const b = h('button', {type: 'button', class: 'btn', testid: 'rerun-button', title: 'Start a new job with the same request'},
                compact ? 'Re-run' : 'Re-run job');
    b.addEventListener('click', () => run(b, 'rerun', () => api.rerunJob(job.job_id)));
    buttons.push(b);
  }
  if (allowed.delete) {
    const label = compact ? 'Delete' : 'Delete job';
    const b = h('button', {type: 'button', class: 'btn btn-danger', testid: 'delete-button',
                           title: 'Delete the job with its events and result (click twice)'}, label);
    let armed = null;
    b.addEventListener('click', () => {
      if (!armed) {
        b.textContent = 'Confirm delete';
        b.classList.add('armed');
        armed = setTimeout(() => { armed = null; b.textContent = label; b.classList.remove('armed'); }, kDeleteConfirm_ms);
        return;
      }
      clearTimeout(armed);
      armed = null;
      run(b, 'delete', () => api.deleteJob(job.job_id));
    });
    buttons.push(b);
  }
  return buttons;
}
