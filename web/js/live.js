// Follows a mission's Server-Sent Events. EventSource reconnects by itself and sends
// Last-Event-ID, so the server resumes without duplicates; we still drop any sequence we have
// seen. The stream is closed on the completion event (the server then ends it, and
// EventSource would otherwise reconnect forever).
import { eventsUrl } from './api.js';

/**
 * handlers: {onEvent(event), onStatus(text), onFailed(message)}. Returns {close()}.
 */
export function followEvents(id, { onEvent, onStatus = () => {}, onFailed = () => {} }) {
  const source = new EventSource(eventsUrl(id));
  let lastSequence = 0;
  let closed = false;
  const close = () => { closed = true; source.close(); };

  source.onopen = () => onStatus('live');
  source.onmessage = (message) => {
    let event;
    try {
      event = JSON.parse(message.data);
    } catch (error) {
      onStatus(`bad event: ${error.message}`);
      return;
    }
    const sequence = Number(event.sequence || message.lastEventId || 0);
    if (sequence && sequence <= lastSequence) return;
    lastSequence = sequence || lastSequence;
    onEvent(event);
    if (event.completion) {
      close();
      onStatus('ended');
    }
  };
  source.onerror = () => {
    if (closed) return;
    if (source.readyState === EventSource.CLOSED) {
      onFailed('the event stream was refused (see the server log; the page keeps polling)');
    } else {
      onStatus('reconnecting…');
    }
  };
  return { close, get lastSequence() { return lastSequence; } };
}
